<?xml version="1.0"?>
<!-- Macros shared by exorobowalker_leg.urdf.xacro (the paper's leg) and
     exoleg.urdf.xacro (the human + exoskeleton leg). They read the per-actuator
     xacro:args (role_radius, role_width, role_ratio, role_rotor, role_je). -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro"
       xmlns:drake="http://drake.mit.edu"
       xmlns:exopin="urn:exopin:design:1">
  <!-- an actuator housing: a cylinder on the joint axis (y), sized by its mass -->
  <xacro:macro name="housing" params="role z">
    <visual name="${role}_actuator">
      <origin xyz="0 0 ${z}" rpy="${pi_2} 0 0"/>
      <geometry><cylinder radius="$(arg ${role}_radius)" length="$(arg ${role}_width)"/></geometry>
      <material name="actuator"/>
    </visual>
  </xacro:macro>

  <!-- a massless link drawn as a cylinder of length len below its joint -->
  <xacro:macro name="bar" params="role length">
    <visual name="${role}_bar">
      <origin xyz="0 0 ${-length/2}" rpy="0 0 0"/>
      <geometry><cylinder radius="${r_link}" length="${length}"/></geometry>
      <material name="frame"/>
    </visual>
  </xacro:macro>

  <!-- a point mass m at z (zero rotational inertia: the paper's model) -->
  <xacro:macro name="point_mass" params="m z">
    <inertial>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <mass value="${m}"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </xacro:macro>

  <xacro:macro name="transmission" params="role">
    <transmission name="${role}_transmission">
      <type>transmission_interface/SimpleTransmission</type>
      <joint name="${role}">
        <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
      </joint>
      <actuator name="${role}_actuator">
        <hardwareInterface>hardware_interface/EffortJointInterface</hardwareInterface>
        <mechanicalReduction>$(arg ${role}_ratio)</mechanicalReduction>
        <drake:rotor_inertia value="$(arg ${role}_rotor)"/>
        <drake:gear_ratio value="$(arg ${role}_ratio)"/>
        <exopin:reflected_inertia value="$(arg ${role}_je)"/>
      </actuator>
    </transmission>
  </xacro:macro>
  <!-- human + exoskeleton leg (exoleg.urdf.xacro): one rigid part, a link welded to its
       segment's joint frame, with its inertial (principal axes along the segment) and visual.
       p is a dict of strings: name, segment, m, x, z, ixx, iyy, izz, vis (cylinder, box, sphere
       or none), size, vx, vz, vrpy, material -->
  <xacro:macro name="leg_part" params="p">
    <joint name="${p['segment']}_${p['name']}" type="fixed">
      <parent link="${p['segment']}"/>
      <child link="${p['name']}"/>
      <origin xyz="0 0 0" rpy="0 0 0"/>
    </joint>
    <link name="${p['name']}">
      <xacro:if value="${p['m'] != '0.0'}">
        <inertial>
          <origin xyz="${p['x']} 0 ${p['z']}" rpy="0 0 0"/>
          <mass value="${p['m']}"/>
          <inertia ixx="${p['ixx']}" ixy="0" ixz="0" iyy="${p['iyy']}" iyz="0" izz="${p['izz']}"/>
        </inertial>
      </xacro:if>
      <xacro:if value="${p['vis'] == 'cylinder'}">
        <visual name="${p['vname']}">
          <origin xyz="${p['vx']} 0 ${p['vz']}" rpy="${p['vrpy']}"/>
          <geometry><cylinder radius="${p['size'].split()[0]}" length="${p['size'].split()[1]}"/></geometry>
          <material name="${p['material']}"/>
        </visual>
      </xacro:if>
      <xacro:if value="${p['vis'] == 'box'}">
        <visual name="${p['vname']}">
          <origin xyz="${p['vx']} 0 ${p['vz']}" rpy="${p['vrpy']}"/>
          <geometry><box size="${p['size']}"/></geometry>
          <material name="${p['material']}"/>
        </visual>
      </xacro:if>
      <xacro:if value="${p['vis'] == 'sphere'}">
        <visual name="${p['vname']}">
          <origin xyz="${p['vx']} 0 ${p['vz']}" rpy="${p['vrpy']}"/>
          <geometry><sphere radius="${p['size']}"/></geometry>
          <material name="${p['material']}"/>
        </visual>
      </xacro:if>
    </link>
  </xacro:macro>

  <!-- every part of a list, in order -->
  <xacro:macro name="leg_parts" params="items">
    <xacro:if value="${items}">
      <xacro:leg_part p="${items[0]}"/>
      <xacro:leg_parts items="${items[1:]}"/>
    </xacro:if>
  </xacro:macro>

  <!-- a leg joint: revolute about axis when its mode is actuated or passive, fixed (locked at
       0 deg) when none; a transmission when actuated -->
  <xacro:macro name="leg_joint" params="role parent child z axis mode">
    <joint name="${role}" type="${'fixed' if mode == 'none' else 'revolute'}">
      <parent link="${parent}"/>
      <child link="${child}"/>
      <origin xyz="0 0 ${z}" rpy="0 0 0"/>
      <xacro:unless value="${mode == 'none'}">
        <axis xyz="${axis}"/>
        <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
        <dynamics damping="$(arg ${role}_viscous)" friction="$(arg ${role}_coulomb)"/>
      </xacro:unless>
    </joint>
    <xacro:if value="${mode == 'actuated'}">
      <xacro:transmission role="${role}"/>
    </xacro:if>
  </xacro:macro>
</robot>
