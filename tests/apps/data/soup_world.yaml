# Three parts of one OBJ, one object each: the judge's per-object topology in `hoverguard world`.
objects:
  - type: mesh
    name: soup
    path: soup.obj
    split: node
