# Software of the holder rules. The project installs it with pip from the hash-pinned
# environment.lock (make reproduce); this file lets conda users build the same stack.
channels:
  - conda-forge
dependencies:
  - python=3.11
  - pip
  - pip:
      - -e ../..
