#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelon/common/endpoints.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::dds {

Topics make_topics(Participant& p) {
  return {p.topic<msg::WorldStatePubSubType>(kWorld.topic),
          p.topic<msg::WheelTorquePubSubType>(kTorque.topic),
          p.topic<msg::FormationPlanPubSubType>(kPlan.topic),
          p.topic<msg::FormationRequestPubSubType>(kRequest.topic),
          p.topic<msg::FormationStatusPubSubType>(kStatus.topic),
          p.topic<msg::ServiceReadyPubSubType>(kReady.topic),
          p.topic<msg::RobotPosePubSubType>(kPose.topic),
          p.topic<msg::LinkStatusPubSubType>(kLinks.topic),
          p.topic<msg::NetRequestPubSubType>(kNetRequest.topic),
          p.topic<msg::NetStatusPubSubType>(kNetStatus.topic)};
}

}  // namespace echelon::dds
