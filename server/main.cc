// save-planner: the planning server. Serves save.v1.Planner, health and reflection.
#include "server/service/planner_main.h"

int main(int argc, char** argv) { return save::planner::RunPlanner(argc, argv); }
