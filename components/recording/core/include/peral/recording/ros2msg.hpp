#pragma once
// ROS 2 .msg text for MCAP `ros2msg` schemas, derived from the IDL the topic types are generated
// from (the subset idl/ uses: modules, structs, primitive/string/nested members, sequence<T>,
// fixed arrays, and `<Type>_Constants` modules, which become constants of <Type>).
#include <map>
#include <string>
#include <vector>

namespace peral::recording {

class Ros2MsgCatalog {
 public:
  /// Parse IDL sources; returns false with `error` naming the source and token on bad input.
  bool add_idl(const std::string& source_name, const std::string& idl, std::string* error);
  /// Full schema text of `name` ("sensor_msgs/msg/PointCloud2"): its definition followed by each
  /// nested type's, separated the way ROS 2 bags do ("===...===\nMSG: pkg/Type\n"). "" if unknown.
  std::string schema(const std::string& name) const;
  /// The one-type definition (no dependencies); "" if unknown.
  std::string definition(const std::string& name) const;
  std::vector<std::string> names() const;

 private:
  struct Field {
    std::string type;  ///< ros2msg type: float64, string, geometry_msgs/Point, uint8[], float64[9]
    std::string name;
    std::string nested;  ///< full name of a nested type ("" for primitives)
  };
  struct Struct {
    std::vector<Field> fields;
    std::vector<std::string> constants;  ///< "uint8 MODE_STOP=0"
  };
  void collect(const std::string& name, std::vector<std::string>& order) const;
  std::map<std::string, Struct> structs_;
};

/// The catalog of every IDL file in idl/ (embedded at build time).
const Ros2MsgCatalog& builtin_ros2msg_catalog();

}  // namespace peral::recording
