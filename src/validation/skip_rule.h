#pragma once
// When a ground-truth collision check may be skipped. After a clearance query at time t0 proves
// that the vehicle's shape is at least c away from every obstacle, no point of the shape can
// reach an obstacle before t0 + c / v_max if no point of it moves faster than v_max. So a check
// at t0 + elapsed may be skipped exactly when c > v_max * elapsed; at equality contact is already
// possible. Obstacles are static.
//
// Which c and v_max to pass: c = ClearanceResult::clearance_bound - shape.BoundingRadius()
// (ground_truth.h) bounds the distance of the vehicle's bounding sphere, so v_max can be a bound
// on the centre's speed whatever the vehicle's rotation. With the shape's own clearance instead,
// v_max must bound the speed of every point of the shape, |v| + |w| * BoundingRadius().

namespace hoverguard {

// True when no contact is possible yet: last_clearance > v_max * elapsed. False for a NaN or
// non-positive clearance (a contact, or no proof of its absence). last_clearance = +inf (nothing
// anywhere) may be skipped for any finite elapsed time.
// Throws std::invalid_argument for v_max or elapsed negative or not finite, naming the argument.
bool CanSkipCollisionCheck(double last_clearance, double v_max, double elapsed);

// The longest time after the clearance query within which checks may be skipped:
// last_clearance / v_max (skipping is allowed for elapsed strictly below it); 0 for a NaN or
// non-positive clearance; +inf when v_max = 0 and the clearance is positive.
// Throws std::invalid_argument for v_max negative or not finite.
double SkippableTime(double last_clearance, double v_max);

}  // namespace hoverguard
