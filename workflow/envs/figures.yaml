# Software of the figures rules, pinned as in environment.lock (the project installs
# it with pip from that lock: make reproduce; conda users can build it from here).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - pandas==3.1.2
      - matplotlib==3.11.2
      - scipy==1.17.1
      - -e ../..  # gaitfractal itself
