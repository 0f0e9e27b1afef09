name: typo
object:
  - type: box
