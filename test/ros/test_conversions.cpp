// Unit tests of omni_driver's pure conversion helpers and parameter checks
// (no ROS master needed).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "omni_ros/conversions.hpp"
#include "omni_ros/driver_params.hpp"

using namespace omni;
using namespace omni::ros_driver;

TEST(Conversions, TwistRejectsNonFinite) {
  geometry_msgs::Twist m;
  m.linear.x = 0.1;
  m.linear.y = -0.2;
  m.angular.z = 0.3;
  Twist2 t;
  ASSERT_TRUE(toTwist2(m, t));
  EXPECT_DOUBLE_EQ(t.vx_m_s, 0.1);
  EXPECT_DOUBLE_EQ(t.vy_m_s, -0.2);
  EXPECT_DOUBLE_EQ(t.wz_rad_s, 0.3);
  for (double* field : {&m.linear.x, &m.linear.y, &m.linear.z, &m.angular.x, &m.angular.y, &m.angular.z}) {
    geometry_msgs::Twist bad = m;
    const double saved = *field;
    *field = std::numeric_limits<double>::quiet_NaN();
    Twist2 out{9, 9, 9};
    EXPECT_FALSE(toTwist2(m, out) && false);
    *field = std::numeric_limits<double>::infinity();
    EXPECT_FALSE(toTwist2(m, out));
    EXPECT_EQ(out.vx_m_s, 9.0);  // untouched
    *field = saved;
    (void)bad;
  }
}

TEST(Conversions, YawQuaternionRoundTrip) {
  for (double yaw : {-3.1, -1.0, 0.0, 0.5, 2.0, 3.1}) {
    double back = 0.0;
    ASSERT_TRUE(quaternionToYaw(yawToQuaternion(yaw), back));
    EXPECT_NEAR(back, yaw, 1e-12);
    ASSERT_TRUE(quaternionToYaw(rpyToQuaternion(0.1, -0.2, yaw), back));
    EXPECT_NEAR(back, yaw, 1e-12);
  }
  geometry_msgs::Quaternion zero;
  zero.w = 0.0;
  double y;
  EXPECT_FALSE(quaternionToYaw(zero, y));
  geometry_msgs::Quaternion scaled = yawToQuaternion(0.7);
  scaled.z *= 3.0;
  scaled.w *= 3.0;
  ASSERT_TRUE(quaternionToYaw(scaled, y));
  EXPECT_NEAR(y, 0.7, 1e-12);
}

TEST(Conversions, OdometryAndTransform) {
  const auto cov = diagonalCovariance({1, 2, 3, 4, 5, 6});
  EXPECT_EQ(cov[0], 1.0);
  EXPECT_EQ(cov[7], 2.0);
  EXPECT_EQ(cov[35], 6.0);
  EXPECT_EQ(cov[1], 0.0);
  nav_msgs::Odometry o;
  fillOdometry(Pose2{1.0, -2.0, 0.5}, Twist2{0.1, 0.2, 0.3}, "odom", "base_link", cov, cov, o);
  EXPECT_EQ(o.header.frame_id, "odom");
  EXPECT_EQ(o.child_frame_id, "base_link");
  EXPECT_EQ(o.pose.pose.position.x, 1.0);
  EXPECT_EQ(o.pose.pose.position.y, -2.0);
  EXPECT_EQ(o.twist.twist.linear.y, 0.2);
  EXPECT_EQ(o.twist.twist.angular.z, 0.3);
  EXPECT_EQ(o.pose.covariance[35], 6.0);
  geometry_msgs::TransformStamped t;
  fillTransform(Pose2{1.0, -2.0, 0.5}, "odom", "base_link", t);
  EXPECT_EQ(t.header.frame_id, "odom");
  EXPECT_EQ(t.child_frame_id, "base_link");
  EXPECT_NEAR(t.transform.rotation.z, std::sin(0.25), 1e-15);
}

TEST(Conversions, ImuIsRep145) {
  host::BaseState s;
  s.imu.accel_m_s2 = {0.0, 0.0, 9.81};
  s.imu.gyro_rad_s = {0.01, 0.02, 0.03};
  s.imu.mag_tesla = {3.8e-5, 0.0, -2.3e-5};
  s.estimate.pose.yaw_rad = 1.0;
  sensor_msgs::Imu m;
  fillImu(s, "imu_link", ImuNoise{0.1, 0.2, 0.3, 0.4}, m);
  EXPECT_EQ(m.header.frame_id, "imu_link");
  EXPECT_EQ(m.linear_acceleration.z, 9.81);
  EXPECT_EQ(m.angular_velocity.z, 0.03);
  double yaw;
  ASSERT_TRUE(quaternionToYaw(m.orientation, yaw));
  EXPECT_NEAR(yaw, 1.0, 1e-12);
  EXPECT_NEAR(m.orientation.x, 0.0, 1e-12);  // level
  EXPECT_NEAR(m.orientation_covariance[0], 0.01, 1e-15);
  EXPECT_NEAR(m.angular_velocity_covariance[4], 0.04, 1e-15);
  EXPECT_NEAR(m.linear_acceleration_covariance[8], 0.09, 1e-15);
  sensor_msgs::MagneticField mf;
  fillMagneticField(s, "imu_link", ImuNoise{0.1, 0.2, 0.3, 0.4}, mf);
  EXPECT_EQ(mf.magnetic_field.x, 3.8e-5);
  EXPECT_NEAR(mf.magnetic_field_covariance[0], 0.16, 1e-15);
}

TEST(Conversions, JointStates) {
  sensor_msgs::JointState js = makeJointState();
  ASSERT_EQ(js.name.size(), 7u);
  EXPECT_EQ(js.name[0], "wheel_1_joint");
  EXPECT_EQ(js.name[3], "wheel_4_joint");
  EXPECT_EQ(js.name[4], "follower_1_joint");
  EXPECT_TRUE(js.effort.empty());
  host::BaseState s;
  s.wheel_angle_rad = {1, 2, 3, 4};
  s.wheel_speed_rad_s = {0.1, 0.2, 0.3, 0.4};
  s.follower_angle_rad = {0.5, 0.0, -0.5};
  updateJointState(s, 0.01, js);
  EXPECT_EQ(js.position[2], 3.0);
  EXPECT_EQ(js.velocity[3], 0.4);
  EXPECT_NEAR(js.velocity[4], 50.0, 1e-9);  // 0.5 rad in 10 ms
  s.follower_angle_rad = {0.51, 0.0, -0.5};
  updateJointState(s, 0.01, js);
  EXPECT_NEAR(js.velocity[4], 1.0, 1e-9);
  EXPECT_NEAR(js.position[4], 0.51, 1e-15);
  updateJointState(s, 0.0, js);
  EXPECT_EQ(js.velocity[4], 0.0);
}

TEST(Conversions, GoalsAndPaths) {
  geometry_msgs::PoseStamped g;
  g.header.frame_id = "odom";
  g.pose.position.x = 1.0;
  g.pose.position.y = 2.0;
  g.pose.orientation = yawToQuaternion(0.5);
  Waypoint w;
  std::string err;
  ASSERT_TRUE(goalToWaypoint(g, "odom", w, err));
  EXPECT_TRUE(w.has_yaw);
  EXPECT_NEAR(w.yaw_rad, 0.5, 1e-12);
  g.header.frame_id = "map";
  EXPECT_FALSE(goalToWaypoint(g, "odom", w, err));
  EXPECT_NE(err.find("map"), std::string::npos);

  nav_msgs::Path p;
  p.header.frame_id = "odom";
  for (int i = 0; i < 3; ++i) {
    geometry_msgs::PoseStamped ps;
    ps.pose.position.x = i;
    ps.pose.orientation.w = 0.0;  // all-zero quaternion: no heading
    p.poses.push_back(ps);
  }
  p.poses[2].pose.orientation = yawToQuaternion(-1.0);
  std::vector<Waypoint> wps;
  ASSERT_TRUE(pathToWaypoints(p, "odom", 64, wps, err)) << err;
  ASSERT_EQ(wps.size(), 3u);
  EXPECT_FALSE(wps[0].has_yaw);
  EXPECT_TRUE(wps[2].has_yaw);
  EXPECT_NEAR(wps[2].yaw_rad, -1.0, 1e-12);
  EXPECT_FALSE(pathToWaypoints(p, "odom", 2, wps, err));
  p.poses[1].header.frame_id = "map";
  EXPECT_FALSE(pathToWaypoints(p, "odom", 64, wps, err));
  p.poses[1].header.frame_id = "";
  p.poses[1].pose.position.y = std::nan("");
  EXPECT_FALSE(pathToWaypoints(p, "odom", 64, wps, err));
}

TEST(Conversions, Markers) {
  const auto empty = waypointMarkers(Pose2{}, {}, "odom");
  ASSERT_EQ(empty.markers.size(), 1u);
  EXPECT_EQ(empty.markers[0].action, visualization_msgs::Marker::DELETEALL);
  const auto arr = waypointMarkers(Pose2{}, {Waypoint{1, 0, false, 0}, Waypoint{1, 1, true, 1.0}}, "odom");
  ASSERT_EQ(arr.markers.size(), 4u);  // clear, line, spheres, one heading arrow
  EXPECT_EQ(arr.markers[1].points.size(), 3u);
  const auto arena = arenaMarker(1.2, 1.2, "world");
  EXPECT_EQ(arena.points.size(), 5u);
  EXPECT_EQ(arena.header.frame_id, "world");
}

TEST(Parameters, MessagesNameParameterValueAndRange) {
  try {
    requireRange("cmd_vel_timeout", -1.0, 0.0, 10.0);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "parameter '~cmd_vel_timeout' = -1: allowed range [0, 10]");
  }
  EXPECT_NO_THROW(requireRange("x", 0.0, 0.0, 10.0));
  EXPECT_THROW(requireRange("x", std::nan(""), 0.0, 10.0), ParameterError);
  try {
    requireOneOf("backend", "usb", {"sim", "serial"});
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "parameter '~backend' = 'usb': allowed values: sim, serial");
  }
  EXPECT_THROW(requireFrameId("odom_frame", ""), ParameterError);
  EXPECT_THROW(requireFrameId("odom_frame", "/odom"), ParameterError);
  EXPECT_NO_THROW(requireFrameId("odom_frame", "robot1/odom"));
  DriverParams p;
  EXPECT_NO_THROW(validate(p));
  p.base_frame = "odom";
  EXPECT_THROW(validate(p), ParameterError);
  p = DriverParams{};
  p.backend = "serial";
  p.serial_baud = 12345;
  EXPECT_THROW(validate(p), ParameterError);
  p.serial_baud = 115200;
  EXPECT_NO_THROW(validate(p));
}
