// rostest (two_robots.test): two drivers in the namespaces robot1 and robot2,
// with their own frames, on one master: topics, services and tf do not collide.
#include <gtest/gtest.h>
#include <std_srvs/Empty.h>
#include <tf2_ros/transform_listener.h>

#include "ros_test_util.hpp"

using namespace omni_test;

TEST(TwoRobots, IndependentTopicsFramesAndCommands) {
  ros::NodeHandle nh;
  OdomRecorder odom1(nh, "robot1/odom"), odom2(nh, "robot2/odom");
  ros::Publisher cmd1 = nh.advertise<geometry_msgs::Twist>("robot1/cmd_vel", 10);
  tf2_ros::Buffer tf;
  tf2_ros::TransformListener listener(tf);
  ASSERT_TRUE(waitFor([&] { return odom1.count() > 300 && odom2.count() > 300; }, 90.0))
      << "odom: " << odom1.count() << ", " << odom2.count();
  waitForSubscribers(cmd1);
  nav_msgs::Odometry o1, o2;
  ASSERT_TRUE(odom1.last(o1));
  ASSERT_TRUE(odom2.last(o2));
  EXPECT_EQ(o1.header.frame_id, "robot1/odom");
  EXPECT_EQ(o1.child_frame_id, "robot1/base_link");
  EXPECT_EQ(o2.header.frame_id, "robot2/odom");
  EXPECT_EQ(o2.child_frame_id, "robot2/base_link");

  const ros::WallTime t0 = ros::WallTime::now();
  drive(cmd1, 0.0, 0.2, 0.0, 1.5);
  double vx, vy, wz;
  auto w1 = odom1.since(t0 + ros::WallDuration(0.8));
  auto w2 = odom2.since(t0);
  meanTwist(w1, vx, vy, wz);
  EXPECT_NEAR(vy, 0.2, 0.02) << "robot1 did not follow its cmd_vel";
  meanTwist(w2, vx, vy, wz);
  EXPECT_NEAR(vy, 0.0, 0.005) << "robot2 moved on robot1's command";
  drive(cmd1, 0.0, 0.0, 0.0, 0.1);

  std::string err;
  for (const char* r : {"robot1", "robot2"}) {
    const std::string odom = std::string(r) + "/odom", base = std::string(r) + "/base_link";
    EXPECT_TRUE(tf.canTransform(odom, base, ros::Time(0), ros::Duration(20.0), &err)) << err;
    EXPECT_TRUE(tf.canTransform("world", odom, ros::Time(0), ros::Duration(20.0), &err)) << err;
  }
  // world -> robotN/odom are the two start poses (x = -0.5 and +0.5).
  const auto a = tf.lookupTransform("world", "robot1/odom", ros::Time(0));
  const auto b = tf.lookupTransform("world", "robot2/odom", ros::Time(0));
  EXPECT_NEAR(a.transform.translation.x, -0.5, 1e-9);
  EXPECT_NEAR(b.transform.translation.x, 0.5, 1e-9);

  for (const char* s : {"robot1/omni_driver/reset_odometry", "robot2/omni_driver/reset_odometry"}) {
    EXPECT_TRUE(ros::service::waitForService(s, ros::Duration(10.0))) << s;
  }
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_two_robots");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  return RUN_ALL_TESTS();
}
