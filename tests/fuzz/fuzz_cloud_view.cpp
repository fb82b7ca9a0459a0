// libFuzzer: a PointCloud2 DDS sample as it arrives on the wire (CDR bytes, handed to the type
// support the host registers with Fast DDS), then CloudView over it. Whatever decodes and validates
// must be readable point by point without leaving the data buffer (ASan checks every access).
#include <cstdint>
#include <cstring>

#include "peral/message_traits.hpp"
#include "peral/pointcloud.hpp"
#include "sensor_msgsPubSubTypes.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static peral::TotalTypeSupport<sensor_msgs::msg::PointCloud2PubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(size));
  if (size) std::memcpy(payload.data, data, size);
  payload.length = static_cast<std::uint32_t>(size);
  sensor_msgs::msg::PointCloud2 m;
  if (!type.deserialize(&payload, &m)) return 0;
  const auto v = peral::CloudView::make(m);
  if (!v) return 0;
  float sum = 0;
  for (std::size_t i = 0; i < v->size(); ++i) {
    const auto p = v->point(i);
    sum += p.x + p.y + p.z + p.intensity + p.t;
  }
  if (v->packed() && v->size()) sum += v->packed()[v->size() - 1].x;
  volatile float keep = sum;
  (void)keep;
  return 0;
}
