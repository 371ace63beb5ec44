//! Seeded random states for the dynamics oracles, and a tree URDF in another style.
#![allow(dead_code)]

use trowel_rng::Draw;

/// Seeded random states: the project's generator plus a vector helper.
pub struct Rng(trowel_rng::Rng);

impl Rng {
    pub fn new(seed: u64) -> Rng {
        Rng(trowel_rng::seeded(seed))
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        self.0.range(lo, hi)
    }
    pub fn vec(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| self.0.range(-scale, scale)).collect()
    }
}

/// A small tree written in another style than the shipped arm: a torso on a prismatic lift,
/// two arms (a branch), continuous and fixed joints, mesh-only visuals, inertial frames rotated.
pub const TREE_URDF: &str = r#"<?xml version="1.0"?>
<robot name="two_armed_lift">
  <material name="grey"><color rgba="0.5 0.5 0.5 1"/></material>
  <link name="world_base"/>
  <joint name="base_mount" type="fixed">
    <parent link="world_base"/><child link="pedestal"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 0.3"/>
  </joint>
  <link name="pedestal">
    <inertial><mass value="10"/><inertia ixx="0.3" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.2"/></inertial>
    <visual><geometry><mesh filename="package://lift/meshes/pedestal.stl" scale="0.001 0.001 0.001"/></geometry><material name="grey"/></visual>
  </link>
  <joint name="lift" type="prismatic">
    <parent link="pedestal"/><child link="torso"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="0.5" effort="400" velocity="0.2"/>
  </joint>
  <link name="torso">
    <inertial><origin xyz="0 0 0.1" rpy="0.2 0 0.1"/><mass value="6"/><inertia ixx="0.2" ixy="0.01" ixz="0" iyy="0.15" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="package://lift/meshes/torso.dae"/></geometry></visual>
  </link>
  <joint name="head_mount" type="fixed">
    <parent link="torso"/><child link="head"/><origin xyz="0 0 0.3"/>
  </joint>
  <link name="head">
    <inertial><origin xyz="0.02 0 0.05"/><mass value="1.2"/><inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.003"/></inertial>
  </link>
  <joint name="left_shoulder" type="revolute">
    <parent link="torso"/><child link="left_upper"/>
    <origin xyz="0 0.2 0.25" rpy="-1.5708 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <link name="left_upper">
    <inertial><origin xyz="0.15 0 0" rpy="0 1.5708 0"/><mass value="1.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/></inertial>
  </link>
  <joint name="left_elbow" type="continuous">
    <parent link="left_upper"/><child link="left_fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 1 1"/>
  </joint>
  <link name="left_fore">
    <inertial><origin xyz="0.12 0 0"/><mass value="0.9"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.005"/></inertial>
  </link>
  <joint name="right_shoulder" type="revolute">
    <parent link="torso"/><child link="right_upper"/>
    <origin xyz="0 -0.2 0.25" rpy="1.5708 0 0"/><axis xyz="0 0 -1"/>
    <limit lower="-2" upper="2" effort="50" velocity="2"/>
  </joint>
  <link name="right_upper">
    <inertial><origin xyz="0.15 0 0"/><mass value="1.5"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.012" iyz="0" izz="0.012"/></inertial>
  </link>
  <joint name="right_wrist" type="revolute">
    <parent link="right_upper"/><child link="right_hand"/>
    <origin xyz="0.3 0 0" rpy="0 0 0.5"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="4"/>
  </joint>
  <link name="right_hand">
    <inertial><origin xyz="0.05 0.01 0"/><mass value="0.4"/><inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0004" iyz="0" izz="0.0004"/></inertial>
  </link>
  <joint name="right_tool" type="fixed">
    <parent link="right_hand"/><child link="right_tcp"/><origin xyz="0.1 0 0"/>
  </joint>
  <link name="right_tcp"/>
</robot>
"#;
