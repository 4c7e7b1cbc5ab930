// rosparam -> options struct, with the cores' own loader: the node's private namespace is converted
// to YAML and read by monitor_common::OptionsFromYaml, so an unknown key, a wrong type or an
// invalid value is an error naming "rosparam <namespace>" and the key path, exactly as for a YAML
// file.
#ifndef MONITOR_ROS_COMMON_ROS_PARAMS_H_
#define MONITOR_ROS_COMMON_ROS_PARAMS_H_

#include <string>

#include <ros/node_handle.h>
#include <xmlrpcpp/XmlRpcValue.h>

#include "monitor_common/options.h"

namespace monitor_ros_common {

// YAML view of an XmlRpc parameter tree (structs -> maps, arrays -> sequences).
YAML::Node XmlRpcToYaml(const XmlRpc::XmlRpcValue& value);

// The whole parameter tree under the node handle's namespace (empty map when there is none).
YAML::Node NamespaceParams(const ros::NodeHandle& nh);

// Loads Options from the node handle's namespace. Throws monitor_common::OptionsError.
template <class Options>
Options LoadOptions(const ros::NodeHandle& nh) {
  return monitor_common::OptionsFromYaml<Options>(NamespaceParams(nh),
                                                  "rosparam " + nh.getNamespace());
}

// Logs "<who>: invalid parameters: <message>" at FATAL level and requests a shutdown.
void ReportFatalParamError(const std::string& who, const std::string& message);

// For a nodelet's onInit: loads Options or logs one FATAL line and shuts the node down (returns
// false). Unknown or invalid keys never fall back to defaults.
template <class Options>
bool LoadOptionsOrShutdown(const ros::NodeHandle& nh, const std::string& who, Options* options) {
  try {
    *options = LoadOptions<Options>(nh);
    return true;
  } catch (const monitor_common::OptionsError& e) {
    ReportFatalParamError(who, e.what());
    return false;
  }
}

}  // namespace monitor_ros_common

#endif  // MONITOR_ROS_COMMON_ROS_PARAMS_H_
