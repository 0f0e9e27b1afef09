# Generated hills: seeded fractal terrain (summed value-noise octaves) 300 m x 300 m on 1.5 m
# cells, 30 m from the lowest to the highest point, hills about 120 m wide with smaller ones on
# them; the steepest triangle is 32 degrees. The grid's centre is at (130, 0): x from -20 to 280,
# y from -150 to 150. A batch with `world_seed: true` flies new hills each run.
name: hills
seed: 7
objects:
  - type: fractal_terrain
    name: hills
    size: [300, 300]       # [m] north, east
    cell_size: 1.5         # [m]
    relief: 30             # [m] highest minus lowest
    wavelength: 120        # [m] the largest hills' lattice spacing
    octaves: 4
    persistence: 0.45
    origin: [130, 0, 0]    # [m] NED: the grid's centre, on the datum
