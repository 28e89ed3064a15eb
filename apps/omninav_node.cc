// omninav_node: the navigation node (rosnode/nodes.h; README "ROS").
#include "omninav/rosnode/nodes.h"

int main(int argc, char** argv) { return omninav::rosnode::RunNavigationNode(argc, argv); }
