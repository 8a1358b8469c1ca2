#include "echelon.h"
#include "echelon/common/dds.hpp"
#include "echelonPubSubTypes.h"

namespace echelon::dds {

Topics make_topics(Participant& p) {
  return {p.topic<msg::WorldStatePubSubType>(kWorldTopic),
          p.topic<msg::WheelTorquePubSubType>(kTorqueTopic),
          p.topic<msg::FormationPlanPubSubType>(kPlanTopic),
          p.topic<msg::FormationRequestPubSubType>(kRequestTopic),
          p.topic<msg::FormationStatusPubSubType>(kStatusTopic),
          p.topic<msg::ServiceReadyPubSubType>(kReadyTopic),
          p.topic<msg::RobotPosePubSubType>(kPoseTopic),
          p.topic<msg::LinkStatusPubSubType>(kLinkTopic),
          p.topic<msg::NetRequestPubSubType>(kNetRequestTopic),
          p.topic<msg::NetStatusPubSubType>(kNetStatusTopic)};
}

}  // namespace echelon::dds
