,objects:
    - tNpe: p'yramid