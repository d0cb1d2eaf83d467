// map -> odom for the tf timer (mapping_node's publishTransform) never waits on the mapper:
// a cloud integrated into every particle's OctoMap holds the pipeline's lock for up to a
// second under load, and a blocking read stopped map -> odom meanwhile (move_base_server
// then dropped the scans it could not place, about one in ten during whole searches).
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <mutex>
#include <optional>

#include "mapping_pipeline.h"
#include "pipeline_test_support.h"

namespace aos {
namespace mapping {

class MappingPipelineTestPeer {
 public:
  static std::mutex& mapperMutex(MappingPipeline& p) { return p.mutex_; }
};

namespace {

using test_support::planarTransform;

TEST(PipelineTf, MapToOdomForTfNeverWaitsOnTheMapper) {
  ros::Time::init();
  MappingPipeline pipeline(test_support::twoParticleOptions());
  tf2::BufferCore tf(ros::Duration(100.0));
  tf.setTransform(planarTransform("base_footprint", "laser", 0, 0, 0.15, 0), "test", true);
  for (int i = 0; i <= 20; ++i)
    tf.setTransform(planarTransform("odom", "base_footprint", 0.01 * i, 0, 0, 0.1 * i), "test");
  const sensor_msgs::LaserScan scan = test_support::laserScan(0.0);

  EXPECT_FALSE(pipeline.mapToOdomNonBlocking());  // before the first scan: nothing to publish
  ASSERT_TRUE(pipeline.handleScan(scan, tf));
  const slam::Pose2 current = pipeline.mapToOdom();
  const std::optional<slam::Pose2> free = pipeline.mapToOdomNonBlocking();
  ASSERT_TRUE(free);
  EXPECT_EQ(free->x, current.x);
  EXPECT_EQ(free->y, current.y);
  EXPECT_EQ(free->theta, current.theta);
  // the mapper busy (its lock held, as while a cloud goes into every particle's OctoMap):
  // the last value comes back at once; the blocking read waits for the lock
  std::unique_lock<std::mutex> busy(MappingPipelineTestPeer::mapperMutex(pipeline));
  auto answer = std::async(std::launch::async, [&pipeline] { return pipeline.mapToOdomNonBlocking(); });
  const bool ready = answer.wait_for(std::chrono::seconds(5)) == std::future_status::ready;
  busy.unlock();
  ASSERT_TRUE(ready) << "mapToOdomNonBlocking waited on the mapper's lock";
  const std::optional<slam::Pose2> cached = answer.get();
  ASSERT_TRUE(cached);
  EXPECT_EQ(cached->x, current.x);
  EXPECT_EQ(cached->theta, current.theta);
}

}  // namespace
}  // namespace mapping
}  // namespace aos
