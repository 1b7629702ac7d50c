# Software of the records rules, pinned as in environment.lock (the project installs
# it with pip from that lock: make reproduce; conda users can build it from here).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - numpy==2.4.6
      - pandas==3.1.2
      - wfdb==4.3.1
      - -e ../..  # gaitfractal itself
