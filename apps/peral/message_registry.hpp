#pragma once
// Every PERAL topic type by its DDS name, with a printer, for `peral topics` and `peral echo`.
#include <string>
#include <vector>

#include "peral/message_traits.hpp"

namespace peral::cli {

struct MessageType {
  const TypeOps* ops;
  std::string dds_name;                   ///< e.g. peral::msg::dds_::WheelCommand_
  std::string (*print)(const void* msg);  ///< YAML-ish text of one sample
};

const std::vector<MessageType>& message_types();
const MessageType* find_message_type(const std::string& dds_or_cpp_name);

}  // namespace peral::cli
