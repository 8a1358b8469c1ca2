// The generated types of Fast DDS 2.9 (fastddsgen 2.x) catch only NotEnoughMemoryException
// when they deserialize a sample: one with an unknown encapsulation kind, or any other Fast
// CDR error, from any participant on the domain, terminated the process that received it
// (eProsima/Fast-DDS#3422; found here by tests/fuzz/fuzz_samples.cpp). Every type the project
// registers is wrapped in this: such a sample is dropped (deserialize returns false and the
// middleware discards it), as later Fast DDS versions do.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace echelon::dds {

template <class PubSubType>
class Guarded : public PubSubType {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return PubSubType::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace echelon::dds
