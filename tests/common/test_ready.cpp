// Whose partition a service_ready word must come from (under DDS Security a word from another
// partition is dropped: ready.hpp).
#include <gtest/gtest.h>

#include "echelon/common/ready.hpp"

namespace echelon::ready {
namespace {

TEST(ReadyWords, ARobotSpeaksFromItsOwnPartitionAndAServiceFromItsOwn) {
  EXPECT_EQ(partition_of("echelon.robot.3"), "robot_3");
  EXPECT_EQ(partition_of("echelon.robot.4294967295"), "robot_4294967295");
  EXPECT_EQ(partition_of("echelon.recorder"), "service_recorder");
  EXPECT_EQ(partition_of("echelon.manager"), "service_manager");
  // A word after the speaker's name is still the speaker's.
  EXPECT_EQ(partition_of(kSimFinished), "service_sim");
}

TEST(ReadyWords, ANameOfNoRobotOrServiceHasNoPartition) {
  for (const char* name : {"", "echelon.", "echelon..x", "recorder", "echelon.robot.",
                           "echelon.robot.x", "echelon.robot.3.x", "echelon.robot.-1",
                           "echelon.robot.4294967296", "echelon.robot.99999999999999999999",
                           // Another spelling of robot 1 would count as another service ready.
                           "echelon.robot.01", "echelon.robot.+1", "echelon.robot. 1"})
    EXPECT_EQ(partition_of(name), std::nullopt) << name;
}

}  // namespace
}  // namespace echelon::ready
