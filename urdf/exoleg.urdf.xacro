<?xml version="1.0"?>
<!-- The human + exoskeleton leg (docs/conventions.md, "Beyond the paper"): hip, knee and ankle
     in the sagittal plane, pelvis fixed. Frame: x forward, z up; joints rotate about y. Hip axis
     -y (flexion positive), knee +y (flexion positive), ankle -y (dorsiflexion positive; at 0 deg
     the foot is at right angles to the shank). Each moving segment (thigh, shank, foot) is a
     massless joint frame; its parts are links welded to it, named exo_* (bars, cuffs, actuator
     housings) or human_* (the subject's segments). Every number is an argument; exopin.leg.urdf
     renders this file with xacro. -->
<robot xmlns:xacro="http://www.ros.org/wiki/xacro"
       xmlns:drake="http://drake.mit.edu"
       xmlns:exopin="urn:exopin:design:1"
       name="$(arg name)">

  <xacro:arg name="name" default="exoleg"/>
  <xacro:arg name="knee_z" default="-0.42"/>
  <xacro:arg name="ankle_z" default="-0.42"/>
  <xacro:arg name="mujoco" default="true"/>
  <xacro:arg name="hip_mode" default="actuated"/>
  <xacro:arg name="knee_mode" default="actuated"/>
  <xacro:arg name="ankle_mode" default="none"/>
  <xacro:arg name="parts" default="[]"/>
  <xacro:arg name="record" default="{}"/>
  <xacro:arg name="note" default=""/>
  <xacro:arg name="link_radius" default="0.015"/>

  <xacro:property name="r_link" value="$(arg link_radius)"/>
  <xacro:property name="pi_2" value="1.5707963267948966"/>

  <material name="frame"><color rgba="0.75 0.75 0.78 1"/></material>
  <material name="actuator"><color rgba="0.20 0.35 0.75 1"/></material>
  <material name="pelvis"><color rgba="0.35 0.35 0.35 1"/></material>
  <material name="cuff"><color rgba="0.15 0.15 0.15 1"/></material>
  <material name="skin"><color rgba="0.94 0.76 0.64 0.45"/></material>

  <xacro:include filename="exoleg_macros.xacro"/>

  <exopin:exo version="1" note="$(arg note)" record="$(arg record)"/>

  <xacro:if value="$(arg mujoco)">
    <!-- MuJoCo: keep the inertials exactly as given (no inertia from geoms, no fusing); a massless
         moving frame (the foot of an exoskeleton without a human) gets 1e-14 kg -->
    <mujoco>
      <compiler angle="radian" inertiafromgeom="false" fusestatic="false" discardvisual="true"
                balanceinertia="false" boundmass="1e-14" boundinertia="1e-14"/>
    </mujoco>
  </xacro:if>

  <link name="pelvis"/>
  <link name="thigh"/>
  <link name="shank"/>
  <link name="foot"/>
  <xacro:leg_joint role="hip" parent="pelvis" child="thigh" z="0" axis="0 -1 0" mode="$(arg hip_mode)"/>
  <xacro:leg_joint role="knee" parent="thigh" child="shank" z="$(arg knee_z)" axis="0 1 0"
                   mode="$(arg knee_mode)"/>
  <xacro:leg_joint role="ankle" parent="shank" child="foot" z="$(arg ankle_z)" axis="0 -1 0"
                   mode="$(arg ankle_mode)"/>
  <xacro:leg_parts items="${$(arg parts)}"/>
</robot>
