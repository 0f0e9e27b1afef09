#pragma once
// PerceptionUpdate, what one perception update hands to the avoidance law (control's
// PerceivedObstacles: planes in the world frame with stable ids, returns when the law asks for
// them) with, per plane, the estimated closest surface point (for scoring the planes against the
// ground truth) and the stages' timing: defined with the perception seam, src/loop/perception.h.

#include "src/loop/perception.h"
