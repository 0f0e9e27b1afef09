# A small furnished room: meshes/small_room.obj (4 m x 5 m inside, 2.6 m high, a door in its
# south wall, a ceiling and a table), one object per part, with a cabinet, a column and a lamp
# as primitives. The room's floor is at z = 0, its interior x in [-2.5, 2.5], y in [-2, 2].
name: room
objects:
  - type: mesh
    name: room
    path: ../meshes/small_room.obj
    frame: y_up   # OBJ convention: x right, y up, z toward the viewer
    split: node   # floor, ceiling, four walls, table: one object each
  - type: box
    name: cabinet
    size: [1.2, 0.6, 1.8]
    position: [1.5, -1.65, -0.9]
  - type: cylinder
    name: column
    radius: 0.2
    length: 2.6         # floor to ceiling, along the object's z (vertical)
    position: [-1.0, -1.0, -1.3]
  - type: sphere
    name: lamp
    radius: 0.25
    position: [0.0, 0.0, -2.2]
