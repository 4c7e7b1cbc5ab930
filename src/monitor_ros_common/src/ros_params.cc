#include "monitor_ros_common/ros_params.h"

#include <ros/ros.h>

namespace monitor_ros_common {

YAML::Node XmlRpcToYaml(const XmlRpc::XmlRpcValue& value_in) {
  XmlRpc::XmlRpcValue value = value_in;  // the accessors are non-const
  switch (value.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return YAML::Node(static_cast<bool>(value));
    case XmlRpc::XmlRpcValue::TypeInt:
      return YAML::Node(static_cast<int>(value));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return YAML::Node(static_cast<double>(value));
    case XmlRpc::XmlRpcValue::TypeString:
      return YAML::Node(static_cast<std::string>(value));
    case XmlRpc::XmlRpcValue::TypeArray: {
      YAML::Node seq(YAML::NodeType::Sequence);
      for (int i = 0; i < value.size(); ++i) seq.push_back(XmlRpcToYaml(value[i]));
      return seq;
    }
    case XmlRpc::XmlRpcValue::TypeStruct: {
      YAML::Node map(YAML::NodeType::Map);
      for (auto it = value.begin(); it != value.end(); ++it) {
        map[it->first] = XmlRpcToYaml(it->second);
      }
      return map;
    }
    default:
      return YAML::Node(value.toXml());
  }
}

YAML::Node NamespaceParams(const ros::NodeHandle& nh) {
  XmlRpc::XmlRpcValue tree;
  if (!nh.getParam(nh.getNamespace(), tree) || tree.getType() != XmlRpc::XmlRpcValue::TypeStruct) {
    return YAML::Node(YAML::NodeType::Map);
  }
  return XmlRpcToYaml(tree);
}

void ReportFatalParamError(const std::string& who, const std::string& message) {
  ROS_FATAL("%s: invalid parameters: %s", who.c_str(), message.c_str());
  ros::shutdown();
}

}  // namespace monitor_ros_common
