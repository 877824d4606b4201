#pragma once
// Everything a vehicle-software user needs: #include <bevplan/bevplan.hpp>.
#include "bevplan/config.hpp"
#include "bevplan/errors.hpp"
#include "bevplan/goal.hpp"
#include "bevplan/grid_view.hpp"
#include "bevplan/plan_result.hpp"
#include "bevplan/planner.hpp"
#include "bevplan/point_motion.hpp"
#include "bevplan/rolling_planner.hpp"
#include "bevplan/safety_field.hpp"
#include "bevplan/speed_profile.hpp"
#include "bevplan/trajectory_check.hpp"
