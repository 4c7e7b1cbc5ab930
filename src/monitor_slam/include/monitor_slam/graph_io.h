// Pose-graph files.
//
// Read: g2o (VERTEX_SE2, EDGE_SE2, VERTEX_SE3:QUAT, EDGE_SE3:QUAT, FIX) and TORO 2D (VERTEX2,
// EDGE2; also VERTEX/EDGE, the older TORO tags). Information matrices are stored as their upper
// triangle:
//   g2o EDGE_SE2:  I11 I12 I13 I22 I23 I33 (row-major upper triangle over x, y, theta)
//   TORO EDGE2:    I11 I12 I22 I33 I13 I23 (TORO's own order)
//   EDGE_SE3:QUAT: the 21 entries of the upper triangle, row-major over (x, y, z, qx, qy, qz)
// Blank lines and lines starting with '#' are skipped; other g2o tags (PARAMS_*, VERTEX_XY, ...)
// are errors, since silently dropping them would change the problem. Every error is an
// monitor_common::InputError "file:line: what": malformed or missing numbers, a non-finite value,
// a non-positive-definite information matrix, a duplicate vertex, an edge to a missing vertex, a
// file that mixes 2D and 3D, an empty graph.
//
// Write: g2o, atomically (temporary file then rename), with 9 significant digits.
#ifndef MONITOR_SLAM_GRAPH_IO_H_
#define MONITOR_SLAM_GRAPH_IO_H_

#include <string>

#include "monitor_slam/pose_graph.h"

namespace monitor_slam {

PoseGraph ReadPoseGraph(const std::string& path);
// Same parser on text already in memory; `name` is used in error messages.
PoseGraph ParsePoseGraph(const std::string& text, const std::string& name);

void WriteG2o(const PoseGraph& graph, const std::string& path);
std::string FormatG2o(const PoseGraph& graph);

}  // namespace monitor_slam

#endif  // MONITOR_SLAM_GRAPH_IO_H_
