#pragma once
// Binds a generated message type to its Fast DDS type support, so Context::publish<T> can
// create DDS topics without knowing the type. Specialised for every IDL type in msgs.hpp.
#include <functional>
#include <memory>
#include <string>

namespace eprosima::fastdds::dds {
class TopicDataType;
}
namespace eprosima::fastrtps::rtps {
struct SerializedPayload_t;
}

namespace peral {

template <class T>
struct MessageTraits;  // { static constexpr const char* name; using PubSubType = ...; }

/// Type-erased operations the host needs for a message type.
struct TypeOps {
  std::string name;  ///< C++ type name, also the key that checks pub/sub agree
  std::function<eprosima::fastdds::dds::TopicDataType*()> make_type_support;
  std::function<std::shared_ptr<void>()> make_sample;
};

/// fastddsgen's type support catches only NotEnoughMemoryException while decoding; a sample
/// from another participant with a bad encapsulation header throws BadParamException through
/// Fast DDS into the reading thread (std::terminate). Decoding outside bytes is total here: any
/// exception is a rejected sample (Fast DDS drops it).
template <class Base>
struct TotalTypeSupport final : Base {
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return Base::deserialize(payload, data);
    } catch (...) {
      return false;
    }
  }
};

template <class T>
const TypeOps& type_ops() {
  static const TypeOps ops{
      MessageTraits<T>::name,
      [] { return new TotalTypeSupport<typename MessageTraits<T>::PubSubType>(); },
      [] { return std::static_pointer_cast<void>(std::make_shared<T>()); }};
  return ops;
}

}  // namespace peral

#define PERAL_MESSAGE(T)                    \
  template <>                               \
  struct peral::MessageTraits<T> {          \
    static constexpr const char* name = #T; \
    using PubSubType = T##PubSubType;       \
  };
