# Ground truth with FCL: clearance, closest points and collisions against the world model.
