# An empty world: the mission loader only checks that a mission's world file exists.
name: empty
objects: []
