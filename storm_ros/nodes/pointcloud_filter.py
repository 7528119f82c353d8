"""
``pointcloud_filter``: depth-camera cloud + filtered joint states -> scene and robot clouds.

Subscribes /camera/depth/points (camera optical frame) and
/storm/joint_states_filtered; publishes /storm/scene_points (panda_link0,
reliable + transient-local, so a late planner still gets the static scene) and
/storm/robot_points (points on the robot's collision geometry at each frame's
joint state, panda_link0). The camera-to-base extrinsic is the camera.* group
of parameters (defaults: config/camera.yaml). A cloud without float32 x/y/z,
in another frame, or without a joint state near its stamp is rejected with one
log line per kind per second; the last good scene stays published.

The camera topic is subscribed twice, best effort (a streaming camera) and
transient-local (a camera that latches one cloud, possibly before this node
started); a cloud that both deliver is used once. In static mode both
subscriptions end once the scene is captured (the simulated camera then stops
rendering, and /storm/robot_points stops), and come back with a settings
change, which captures the scene again. When the clock goes back (the
simulator restarted) the joint states of the old run are forgotten.

A frame that gives no new scene (refused, dropped, one of a static capture's
first frames, or not needed any more) is reported on /storm/frame_settled
(std_msgs/Header, the frame's stamp); for one that does, the planner reports
it once it holds the grid. The lockstep simulator waits for that
(storm_ros.sim.frame_gate).
"""

from rclpy.event_handler import SubscriptionEventCallbacks
from rclpy.node import Node
from sensor_msgs.msg import JointState, PointCloud2
from std_msgs.msg import Header
from storm_ros import topics
from storm_ros.camera_settings import load_camera_settings
from storm_ros.nodes.cdr import JointStateDecoder
from storm_ros.nodes.clock_reset import on_clock_reset
from storm_ros.nodes.diagnostics import FaultReporter
from storm_ros.nodes.launch import run_node
from storm_ros.nodes.messages import (
    cloud_to_xyz, joint_state_arrays, stamp_to_seconds, xyz_to_cloud)
from storm_ros.nodes.parameters import SettingsParameters
from storm_ros.nodes.qos import LATCHED, RELIABLE, SENSOR
from storm_ros.perception.cloud_filter import PointCloudFilterSettings
from storm_ros.perception.scene_perception import FrameResult, ScenePerception
from storm_ros.robot.model import RobotModel


class PointCloudFilterNode(Node):
    """Thin rclpy wrapper around one ScenePerception."""

    def __init__(self):
        super().__init__('pointcloud_filter')
        model = RobotModel.load()
        self.names = model.joint_names
        self.base_frame = model.base_link
        self.camera = SettingsParameters(self, load_camera_settings(), prefix='camera.',
                                         on_change=self._on_settings)
        self.parameters = SettingsParameters(self, PointCloudFilterSettings.defaults(),
                                             on_change=self._on_settings)
        self.perception = ScenePerception(model, self.parameters.current,
                                          self.camera.current.camera_to_base())
        self.reporter = FaultReporter(self)
        self._decode_state = JointStateDecoder()
        self.scene_publisher = self.create_publisher(PointCloud2, topics.SCENE_POINTS, LATCHED)
        self.robot_publisher = self.create_publisher(PointCloud2, topics.ROBOT_POINTS,
                                                     RELIABLE)
        self.settled_publisher = self.create_publisher(Header, topics.FRAME_SETTLED, RELIABLE)
        self._last_cloud_stamp = None
        self.create_subscription(JointState, topics.FILTERED_JOINT_STATES,
                                 self._on_joint_state, SENSOR, raw=True)
        self._camera_subscriptions = []
        self._subscribe_camera()
        self._clock_reset = on_clock_reset(self, lambda *_: self._forget_joint_states())

    def _forget_joint_states(self) -> None:
        self.perception.forget_joint_states()
        self._last_cloud_stamp = None

    def _subscribe_camera(self) -> None:
        if self._camera_subscriptions:
            return
        for qos in (SENSOR, LATCHED):  # a streaming camera is incompatible with LATCHED: quiet
            self._camera_subscriptions.append(self.create_subscription(
                PointCloud2, topics.CAMERA_POINTS, self._on_cloud, qos,
                event_callbacks=SubscriptionEventCallbacks(incompatible_qos=lambda _: None)))

    def _unsubscribe_camera(self) -> None:
        """End the camera subscriptions (from a one-shot timer: never inside their callback)."""
        self._unsubscribe_timer.cancel()
        self.destroy_timer(self._unsubscribe_timer)
        if self.perception.capturing:
            return  # a settings change started a new capture meanwhile
        for subscription in self._camera_subscriptions:
            self.destroy_subscription(subscription)
        self._camera_subscriptions = []
        self.get_logger().info('static scene kept: camera unsubscribed until a settings change')

    def _on_settings(self, _settings) -> None:
        self.perception.configure(self.parameters.current, self.camera.current.camera_to_base())
        self._subscribe_camera()
        if self.parameters.current.mode == 'static':
            self.get_logger().info('settings changed: capturing the static scene again')

    def _on_joint_state(self, data: bytes) -> None:
        self.reporter.heard(topics.FILTERED_JOINT_STATES)
        try:
            msg = self._decode_state(data)
            position = joint_state_arrays(msg, self.names)[0]
        except ValueError as exc:
            self.reporter.fault('joint state', str(exc))
            return
        result = self.perception.add_joint_state(msg.stamp, position)
        if result is not None:
            self._publish(result)

    def _on_cloud(self, msg: PointCloud2) -> None:
        stamp = (msg.header.stamp.sec, msg.header.stamp.nanosec)
        if stamp == self._last_cloud_stamp:
            return
        if not self.perception.capturing:
            self._settled(msg.header)
            return
        self._last_cloud_stamp = stamp
        self.reporter.count('clouds received')
        frame = self.camera.current.frame_id
        if msg.header.frame_id != frame:
            self.reporter.fault('cloud frame', f'cloud in frame {msg.header.frame_id!r}, but '
                                f'the camera extrinsic is for {frame!r}')
            self._settled(msg.header)
            return
        try:
            points = cloud_to_xyz(msg)
        except ValueError as exc:
            self.reporter.fault('cloud fields', f'{exc}; keeping the last good scene')
            self._settled(msg.header)
            return
        self._publish(self.perception.add_frame(stamp_to_seconds(msg.header.stamp), points,
                                                msg.header))

    def _settled(self, header) -> None:
        """Report that the frame with this header gives no new scene."""
        self.settled_publisher.publish(header)

    def _publish(self, result: FrameResult) -> None:
        if result.status == 'pending':
            return
        header = result.tag
        if result.status == 'no joint state':
            gap = ('none received' if result.joint_state_gap is None
                   else f'nearest {result.joint_state_gap:.3f} s away')
            self.reporter.fault('no joint state', f'cloud at {result.stamp:.3f} s dropped: no '
                                f'joint state near its stamp ({gap})', rejected=False)
            self._settled(header)
            return
        self.robot_publisher.publish(xyz_to_cloud(result.robot_points, self.base_frame,
                                                  header.stamp))
        if result.scene is None:
            self._settled(header)
            return
        self.scene_publisher.publish(xyz_to_cloud(result.scene, self.base_frame, header.stamp))
        self.reporter.count('scenes published')
        if self.parameters.current.mode == 'static':
            self.get_logger().info(f'static scene: {len(result.scene)} points')
            self._unsubscribe_timer = self.create_timer(0.0, self._unsubscribe_camera)


def main(args=None) -> None:
    """Run the pointcloud_filter node until shutdown."""
    run_node(PointCloudFilterNode, args)


if __name__ == '__main__':
    main()
