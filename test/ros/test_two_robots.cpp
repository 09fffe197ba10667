// rostest (two_robots.test): driver.launch robot_name:=robot1 / robot2 on one
// master: namespaces, prefixed frames and URDFs (robot_state_publisher's
// trees), a command to one moves only that one, robot2 ignores goals
// (accept_goals:=false), /diagnostics_agg groups the statuses.
#include <diagnostic_msgs/DiagnosticArray.h>
#include <geometry_msgs/PoseStamped.h>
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
  EXPECT_EQ(o1.child_frame_id, "robot1/base_footprint");
  EXPECT_EQ(o2.header.frame_id, "robot2/odom");
  EXPECT_EQ(o2.child_frame_id, "robot2/base_footprint");

  // Judged on the drivers' stamps: [t0 + 0.8 s, t1] for robot1 (after the ramp), [t0, t1 + 0.5 s]
  // for robot2.
  const ros::Time t0 = ros::Time::now();
  drive(cmd1, 0.0, 0.2, 0.0, 1.5);
  const ros::Time t1 = ros::Time::now();
  ros::WallDuration(0.5).sleep();
  double vx, vy, wz;
  auto w1 = odom1.stamped(t0 + ros::Duration(0.8), t1);
  auto w2 = odom2.stamped(t0, t1 + ros::Duration(0.5));
  ASSERT_GT(w1.size(), 20u);
  ASSERT_GT(w2.size(), 20u);
  meanTwist(w1, vx, vy, wz);
  EXPECT_NEAR(vy, 0.2, 0.02) << "robot1 did not follow its cmd_vel";
  meanTwist(w2, vx, vy, wz);
  EXPECT_NEAR(vy, 0.0, 0.005) << "robot2 moved on robot1's command";
  drive(cmd1, 0.0, 0.0, 0.0, 0.1);

  std::string err;
  for (const std::string r : {"robot1", "robot2"}) {
    // The whole tree of each robot, with its prefix: driver (odom -> base_footprint)
    // and robot_state_publisher (base_footprint -> base_link -> wheels, followers, IMU).
    for (const char* child : {"base_footprint", "base_link", "wheel_1_link", "wheel_4_link",
                              "follower_3_link", "imu_link"}) {
      EXPECT_TRUE(
          tf.canTransform(r + "/odom", r + "/" + child, ros::Time(0), ros::Duration(20.0), &err))
          << r << "/" << child << ": " << err;
    }
    EXPECT_TRUE(tf.canTransform("world", r + "/odom", ros::Time(0), ros::Duration(20.0), &err))
        << err;
  }
  // laser:=true on robot1 only.
  EXPECT_TRUE(tf.canTransform("robot1/base_link", "robot1/laser_link", ros::Time(0),
                              ros::Duration(20.0), &err))
      << err;
  EXPECT_FALSE(tf._frameExists("robot2/laser_link"));
  // No unprefixed frame: the trees do not share links.
  EXPECT_FALSE(tf._frameExists("base_link"));
  EXPECT_FALSE(tf._frameExists("odom"));

  // robot2 has accept_goals false: nobody subscribes to its goal topic.
  ros::Publisher goal1 =
      nh.advertise<geometry_msgs::PoseStamped>("robot1/move_base_simple/goal", 1);
  ros::Publisher goal2 =
      nh.advertise<geometry_msgs::PoseStamped>("robot2/move_base_simple/goal", 1);
  EXPECT_TRUE(waitFor([&] { return goal1.getNumSubscribers() > 0; }, 20.0));
  ros::WallDuration(1.0).sleep();
  EXPECT_EQ(goal2.getNumSubscribers(), 0u);

  // /diagnostics_agg (one aggregator for both) has the analyzer groups with both robots' statuses.
  const auto agg = ros::topic::waitForMessage<diagnostic_msgs::DiagnosticArray>(
      "/diagnostics_agg", nh, ros::Duration(30.0));
  ASSERT_TRUE(agg != nullptr) << "no /diagnostics_agg";
  int found = 0;
  std::string names;
  for (const auto& st : agg->status) {
    names += st.name + "\n";
    for (const char* want : {"/omni_robot/Link/robot1 omni_driver: backend link",
                             "/omni_robot/Motors/robot2 omni_driver: motors",
                             "/omni_robot/IMU/robot1 omni_driver: imu",
                             "/omni_robot/Control loop/robot2 omni_driver: sample loop"}) {
      if (st.name == want) ++found;
    }
  }
  EXPECT_EQ(found, 4) << "analyzer paths missing in /diagnostics_agg:\n" << names;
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
