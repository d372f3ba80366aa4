"""Launch the wavefoil twin graph on a ROS 2 install (ros2 launch wavefoil_twin twin_launch.py).

One process per node, the same layout `wavefoil-twin graph --processes` starts here without
launch. Arguments: config_file (YAML path), dt_s, duration_s, mode (lockstep | realtime),
bag_dir (recorder output, must not exist). Every node gets the same config so all build the
same steppers; the foil and PTO executables run twice (fwd, aft). with_helm:=true adds the
helm node (for a config with a helm: section; the graph CLI starts it by itself).
"""
from launch.actions import DeclareLaunchArgument
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from launch import LaunchDescription

PACKAGE = 'wavefoil_twin'


def generate_launch_description():
    config = LaunchConfiguration('config_file')
    common = {'config_file': config, 'dt_s': LaunchConfiguration('dt_s'),
              'mode': LaunchConfiguration('mode')}

    def node(executable, name, **params):
        return Node(package=PACKAGE, executable=executable, name=name, output='screen',
                    parameters=[{**common, **params}])

    return LaunchDescription([
        DeclareLaunchArgument('config_file', description='run configuration YAML'),
        DeclareLaunchArgument('dt_s', default_value='0.01', description='macro step [s]'),
        DeclareLaunchArgument('duration_s', default_value='60.0', description='sim time [s]'),
        DeclareLaunchArgument('mode', default_value='lockstep',
                              description='lockstep | realtime'),
        DeclareLaunchArgument('bag_dir', default_value='bags/launch',
                              description='recorder output directory'),
        node('wave_source', 'wave_source'),
        node('hull_dynamics', 'hull_dynamics'),
        node('foil', 'foil_fwd', foil_id='fwd'),
        node('foil', 'foil_aft', foil_id='aft'),
        node('pto_generator', 'pto_fwd', pto_id='fwd'),
        node('pto_generator', 'pto_aft', pto_id='aft'),
        DeclareLaunchArgument('with_helm', default_value='false',
                              description='true: start the helm node (config with helm:)'),
        node('mode_controller', 'mode_controller'),
        Node(package=PACKAGE, executable='helm', name='helm', output='screen',
             parameters=[common], condition=IfCondition(LaunchConfiguration('with_helm'))),
        node('recorder', 'recorder', bag_dir=LaunchConfiguration('bag_dir')),
        node('sim_clock', 'sim_clock', duration_s=LaunchConfiguration('duration_s')),
    ])
