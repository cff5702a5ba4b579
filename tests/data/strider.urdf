<?xml version="1.0"?>
<robot name="strider">
<link name="pelvis"><inertial><origin xyz="0.02 0 0.25" rpy="0 0 0"/><mass value="33.0"/><inertia ixx="1.6" ixy="0" ixz="0" iyy="1.6" iyz="0" izz="1.6"/></inertial></link>
<link name="l_thigh"><inertial><origin xyz="0.0 0 -0.14" rpy="0 0 0"/><mass value="2.5"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
<link name="l_shin"><inertial><origin xyz="0.0 0 -0.16" rpy="0 0 0"/><mass value="3.0"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial></link>
<link name="l_foot"><inertial><origin xyz="0.03 0 -0.04" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/></inertial><collision><origin xyz="0.04 0 -0.04" rpy="0 0 0"/><geometry><box size="0.2 0.08 0.08"/></geometry></collision></link>
<joint name="l_hip_pitch" type="revolute"><parent link="pelvis"/><child link="l_thigh"/><origin xyz="0 0.06 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="200" velocity="6"/></joint>
<joint name="l_knee_pitch" type="revolute"><parent link="l_thigh"/><child link="l_shin"/><origin xyz="0 0.0 -0.32" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="2.4" effort="200" velocity="6"/></joint>
<joint name="l_ankle_pitch" type="revolute"><parent link="l_shin"/><child link="l_foot"/><origin xyz="0 0.0 -0.36" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="200" velocity="6"/></joint>
<link name="r_thigh"><inertial><origin xyz="0.0 0 -0.14" rpy="0 0 0"/><mass value="2.5"/><inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.03"/></inertial></link>
<link name="r_shin"><inertial><origin xyz="0.0 0 -0.16" rpy="0 0 0"/><mass value="3.0"/><inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.04"/></inertial></link>
<link name="r_foot"><inertial><origin xyz="0.03 0 -0.04" rpy="0 0 0"/><mass value="1.2"/><inertia ixx="0.006" ixy="0" ixz="0" iyy="0.006" iyz="0" izz="0.006"/></inertial><collision><origin xyz="0.04 0 -0.04" rpy="0 0 0"/><geometry><box size="0.2 0.08 0.08"/></geometry></collision></link>
<joint name="r_hip_pitch" type="revolute"><parent link="pelvis"/><child link="r_thigh"/><origin xyz="0 -0.06 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="200" velocity="6"/></joint>
<joint name="r_knee_pitch" type="revolute"><parent link="r_thigh"/><child link="r_shin"/><origin xyz="0 0.0 -0.32" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="0" upper="2.4" effort="200" velocity="6"/></joint>
<joint name="r_ankle_pitch" type="revolute"><parent link="r_shin"/><child link="r_foot"/><origin xyz="0 0.0 -0.36" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-1.5" upper="1.5" effort="200" velocity="6"/></joint>
</robot>
