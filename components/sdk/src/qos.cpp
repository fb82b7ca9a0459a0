#include "peral/qos.hpp"

namespace peral {

const char* Qos::name() const {
  switch (kind) {
    case Kind::Sensor:
      return "sensor";
    case Kind::State:
      return "state";
    case Kind::Latched:
      return "latched";
  }
  return "?";
}

}  // namespace peral
