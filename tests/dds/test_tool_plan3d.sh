#!/usr/bin/env bash
# test_tool_plan.sh on a dimension: 3 run (paper3d.yaml): a waypoint with a yaw, then a hold; the plans in
# summary.json (tandem/tool_plan3).
TOOL_PLAN_DIMENSION=3 source "$(dirname "${BASH_SOURCE[0]}")/test_tool_plan.sh"
