# Software of the download rules, pinned as in environment.lock (the project installs
# it with pip from that lock: make reproduce; conda users can build it from here).
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - requests==2.34.2
      - urllib3==2.8.0
      - -e ../..  # gaitfractal itself
