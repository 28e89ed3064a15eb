// omninav_sim_node: the simulator as a node (rosnode/nodes.h; README "ROS").
#include "omninav/rosnode/nodes.h"

int main(int argc, char** argv) { return omninav::rosnode::RunSimNode(argc, argv); }
