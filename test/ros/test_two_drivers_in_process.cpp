// rostest (two_drivers_in_process.test): two OmniDriver instances in this one
// process, in namespaces r1 and r2, each on its own simulated backend and
// callback queue. A cmd_vel to one moves that one's odom and not the other's.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <thread>

#include "omni_ros/omni_driver.hpp"
#include "ros_test_util.hpp"

using namespace omni_test;

namespace {

/// One driver in namespace `name`, running its loop on a thread of its own.
class InProcessDriver {
 public:
  InProcessDriver(const std::string& name, double x_m, int seed) {
    const std::string p = "/" + name + "/omni_driver/";
    ros::param::set(p + "backend", std::string("sim"));
    ros::param::set(p + "robot_config", std::string(OMNI_CONFIG_DIR "/robot.yaml"));
    ros::param::set(p + "control_config", std::string(OMNI_CONFIG_DIR "/control.yaml"));
    ros::param::set(p + "odom_frame", name + "/odom");
    ros::param::set(p + "base_frame", name + "/base_footprint");
    ros::param::set(p + "imu_frame", name + "/imu_link");
    ros::param::set(p + "sim/seed", seed);
    XmlRpc::XmlRpcValue pose;
    pose[0] = x_m;
    pose[1] = 0.0;
    pose[2] = 0.0;
    ros::param::set(p + "sim/initial_pose", pose);
    driver_ = std::make_unique<omni::ros_driver::OmniDriver>(
        ros::NodeHandle(name), ros::NodeHandle(name + "/omni_driver"));
    loop_ = std::thread([this] { driver_->run(); });
  }
  ~InProcessDriver() {
    driver_->requestStop();
    loop_.join();
  }
  InProcessDriver(const InProcessDriver&) = delete;
  InProcessDriver& operator=(const InProcessDriver&) = delete;

 private:
  std::unique_ptr<omni::ros_driver::OmniDriver> driver_;
  std::thread loop_;
};

/// Mean body twist of `odom` over [from, to] (the driver's stamps); false
/// with too few samples.
bool meanOver(const OdomRecorder& odom, const ros::Time& from, const ros::Time& to, double& vx,
              double& vy, double& wz) {
  const auto w = odom.stamped(from, to);
  if (w.size() < 20) return false;
  meanTwist(w, vx, vy, wz);
  return true;
}

}  // namespace

TEST(TwoDriversInProcess, EachOdomMovesOnItsOwnCmdVelOnly) {
  ros::NodeHandle nh;
  OdomRecorder odom1(nh, "/r1/odom"), odom2(nh, "/r2/odom");
  ros::Publisher cmd1 = nh.advertise<geometry_msgs::Twist>("/r1/cmd_vel", 10);
  ros::Publisher cmd2 = nh.advertise<geometry_msgs::Twist>("/r2/cmd_vel", 10);
  InProcessDriver r1("r1", -0.5, 11);
  InProcessDriver r2("r2", 0.5, 12);
  // The gyro calibration (2 s of samples) ignores commands: 3 s of samples.
  ASSERT_TRUE(waitFor([&] { return odom1.count() > 300 && odom2.count() > 300; }, 90.0))
      << "odom: " << odom1.count() << ", " << odom2.count();
  waitForSubscribers(cmd1);
  waitForSubscribers(cmd2);

  double vx = 0, vy = 0, wz = 0;
  ros::Time t0 = ros::Time::now();
  drive(cmd1, 0.2, 0.0, 0.0, 1.5);
  ros::Time t1 = ros::Time::now();
  drive(cmd1, 0.0, 0.0, 0.0, 0.5);
  ASSERT_TRUE(meanOver(odom1, t0 + ros::Duration(0.8), t1, vx, vy, wz));
  EXPECT_NEAR(vx, 0.2, 0.02) << "r1 did not follow its cmd_vel";
  ASSERT_TRUE(meanOver(odom2, t0, t1, vx, vy, wz));
  EXPECT_NEAR(vx, 0.0, 0.005) << "r2 moved on r1's command";

  t0 = ros::Time::now();
  drive(cmd2, 0.0, 0.0, 1.0, 1.5);
  t1 = ros::Time::now();
  drive(cmd2, 0.0, 0.0, 0.0, 0.5);
  ASSERT_TRUE(meanOver(odom2, t0 + ros::Duration(0.8), t1, vx, vy, wz));
  EXPECT_NEAR(wz, 1.0, 0.1) << "r2 did not follow its cmd_vel";
  ASSERT_TRUE(meanOver(odom1, t0, t1, vx, vy, wz));
  EXPECT_NEAR(wz, 0.0, 0.02) << "r1 moved on r2's command";
  EXPECT_NEAR(vx, 0.0, 0.005) << "r1 moved on r2's command";
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_two_drivers_in_process");
  ros::AsyncSpinner spinner(2);  // this test's own subscriptions (the global queue)
  spinner.start();
  return RUN_ALL_TESTS();
}
