# Software of the holder rules, pinned as in environment.lock (the project installs
# it with pip from that lock: make reproduce; conda users can build it from here).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - scipy==1.17.1
      - pandas==3.1.2
      - pywavelets==1.9.0
      - mfdfa==0.4.3
      - -e ../..  # gaitfractal itself
