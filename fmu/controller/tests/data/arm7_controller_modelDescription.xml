<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="arm7_controller" guid="{fd809b12-bb1d-e6d0-b484-416d4130c636}" description="Task-space controller of arm7 (7 DOF, generated from arm7.urdf): six control laws (default operational-space inverse dynamics), nullspace posture task, damped least squares, torque and rate limits" generationTool="fmu-controller 0.1.0" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="arm7_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: illegal calls, invalid arguments, failed computations"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logFmiCalls" description="Every FMI function call"/>
    <Category name="logEvents" description="State-machine transitions"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.001"/>
  <ModelVariables>
    <ScalarVariable name="q[1]" valueReference="0" description="Measured joint position, joint joint1" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[2]" valueReference="1" description="Measured joint position, joint joint2" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[3]" valueReference="2" description="Measured joint position, joint joint3" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[4]" valueReference="3" description="Measured joint position, joint joint4" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[5]" valueReference="4" description="Measured joint position, joint joint5" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[6]" valueReference="5" description="Measured joint position, joint joint6" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q[7]" valueReference="6" description="Measured joint position, joint joint7" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[1]" valueReference="7" description="Measured joint velocity, joint joint1" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[2]" valueReference="8" description="Measured joint velocity, joint joint2" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[3]" valueReference="9" description="Measured joint velocity, joint joint3" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[4]" valueReference="10" description="Measured joint velocity, joint joint4" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[5]" valueReference="11" description="Measured joint velocity, joint joint5" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[6]" valueReference="12" description="Measured joint velocity, joint joint6" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dq[7]" valueReference="13" description="Measured joint velocity, joint joint7" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[1]" valueReference="14" description="Desired tip position in the base frame (reference = 0), task axis x" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[2]" valueReference="15" description="Desired tip position in the base frame (reference = 0), task axis y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="p_d[3]" valueReference="16" description="Desired tip position in the base frame (reference = 0), task axis z" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="quat_d[1]" valueReference="17" description="Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)" causality="input" variability="continuous">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="quat_d[2]" valueReference="18" description="Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="quat_d[3]" valueReference="19" description="Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="quat_d[4]" valueReference="20" description="Desired tip orientation quaternion (w, x, y, z), normalised internally (reference = 0)" causality="input" variability="continuous">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[1]" valueReference="21" description="Desired tip twist, feed-forward (reference = 0), task axis x" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[2]" valueReference="22" description="Desired tip twist, feed-forward (reference = 0), task axis y" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[3]" valueReference="23" description="Desired tip twist, feed-forward (reference = 0), task axis z" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[4]" valueReference="24" description="Desired tip twist, feed-forward (reference = 0), task axis rotation x" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[5]" valueReference="25" description="Desired tip twist, feed-forward (reference = 0), task axis rotation y" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="v_d[6]" valueReference="26" description="Desired tip twist, feed-forward (reference = 0), task axis rotation z" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[1]" valueReference="27" description="Desired tip acceleration, feed-forward (reference = 0), task axis x" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[2]" valueReference="28" description="Desired tip acceleration, feed-forward (reference = 0), task axis y" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[3]" valueReference="29" description="Desired tip acceleration, feed-forward (reference = 0), task axis z" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[4]" valueReference="30" description="Desired tip acceleration, feed-forward (reference = 0), task axis rotation x" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[5]" valueReference="31" description="Desired tip acceleration, feed-forward (reference = 0), task axis rotation y" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="a_d[6]" valueReference="32" description="Desired tip acceleration, feed-forward (reference = 0), task axis rotation z" causality="input" variability="continuous">
      <Real unit="rad/s2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[1]" valueReference="33" description="Posture target of the nullspace task (when use_q_null_input), joint joint1" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[2]" valueReference="34" description="Posture target of the nullspace task (when use_q_null_input), joint joint2" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[3]" valueReference="35" description="Posture target of the nullspace task (when use_q_null_input), joint joint3" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[4]" valueReference="36" description="Posture target of the nullspace task (when use_q_null_input), joint joint4" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[5]" valueReference="37" description="Posture target of the nullspace task (when use_q_null_input), joint joint5" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[6]" valueReference="38" description="Posture target of the nullspace task (when use_q_null_input), joint joint6" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_null[7]" valueReference="39" description="Posture target of the nullspace task (when use_q_null_input), joint joint7" causality="input" variability="continuous">
      <Real unit="rad" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="law" valueReference="40" description="Control law: 0 joint PD + g, 1 joint computed torque, 2 Cartesian PD + g, 3 Cartesian PD + g with joint damping, 4 operational-space inverse dynamics, 5 resolved acceleration" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="5" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="task" valueReference="41" description="Controlled task coordinates: 0 pose (6-D), 1 position (3-D)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="reference" valueReference="42" description="Reference source: 0 external inputs, 1 minimum-jerk to ref_p/ref_quat over ref_duration, 2 circle about ref_center, 3 figure-eight about ref_center" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="3" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[1]" valueReference="43" description="Task axis selected (on top of task), task axis x" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[2]" valueReference="44" description="Task axis selected (on top of task), task axis y" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[3]" valueReference="45" description="Task axis selected (on top of task), task axis z" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[4]" valueReference="46" description="Task axis selected (on top of task), task axis rotation x" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[5]" valueReference="47" description="Task axis selected (on top of task), task axis rotation y" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="axis_mask[6]" valueReference="48" description="Task axis selected (on top of task), task axis rotation z" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="ref_p[1]" valueReference="49" description="Minimum-jerk target position (reference = 1), task axis x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_p[2]" valueReference="50" description="Minimum-jerk target position (reference = 1), task axis y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_p[3]" valueReference="51" description="Minimum-jerk target position (reference = 1), task axis z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_quat[1]" valueReference="52" description="Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <ScalarVariable name="ref_quat[2]" valueReference="53" description="Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_quat[3]" valueReference="54" description="Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_quat[4]" valueReference="55" description="Orientation (w, x, y, z) of the internal references (reference = 1, 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_duration" valueReference="56" description="Minimum-jerk duration (reference = 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" start="2"/>
    </ScalarVariable>
    <ScalarVariable name="ref_center[1]" valueReference="57" description="Circle / figure-eight centre (reference = 2, 3), task axis x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_center[2]" valueReference="58" description="Circle / figure-eight centre (reference = 2, 3), task axis y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_center[3]" valueReference="59" description="Circle / figure-eight centre (reference = 2, 3), task axis z" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="ref_radius" valueReference="60" description="Circle radius / figure-eight half-width (reference = 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="ref_frequency" valueReference="61" description="Circle / figure-eight frequency (reference = 2, 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="ref_ori_amplitude" valueReference="62" description="Figure-eight orientation oscillation amplitude about the tool z axis (reference = 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" start="0.3"/>
    </ScalarVariable>
    <ScalarVariable name="kp[1]" valueReference="63" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kp[2]" valueReference="64" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kp[3]" valueReference="65" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kp[4]" valueReference="66" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis rotation x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kp[5]" valueReference="67" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis rotation y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kp[6]" valueReference="68" description="Task stiffness K_P (1/s2 for laws 4, 5; N/m or N.m/rad for laws 2, 3), task axis rotation z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="400"/>
    </ScalarVariable>
    <ScalarVariable name="kd[1]" valueReference="69" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="kd[2]" valueReference="70" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="kd[3]" valueReference="71" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="kd[4]" valueReference="72" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis rotation x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="kd[5]" valueReference="73" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis rotation y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="kd[6]" valueReference="74" description="Task damping K_D, used when use_damping_ratio is false (1/s for laws 4, 5), task axis rotation z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="40"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[1]" valueReference="75" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[2]" valueReference="76" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[3]" valueReference="77" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[4]" valueReference="78" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis rotation x" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[5]" valueReference="79" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis rotation y" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="zeta[6]" valueReference="80" description="Task damping ratio: K_D = 2 zeta sqrt(K_P) when use_damping_ratio, task axis rotation z" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="use_damping_ratio" valueReference="81" description="K_D = 2 zeta sqrt(K_P) (true) or kd (false)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[1]" valueReference="82" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint1" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[2]" valueReference="83" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint2" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[3]" valueReference="84" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint3" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[4]" valueReference="85" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint4" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[5]" valueReference="86" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint5" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[6]" valueReference="87" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint6" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kp_joint[7]" valueReference="88" description="Joint stiffness of the joint-space laws 0, 1 (N.m/rad for law 0, 1/s2 for law 1), joint joint7" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="100"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[1]" valueReference="89" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint1" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[2]" valueReference="90" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint2" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[3]" valueReference="91" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint3" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[4]" valueReference="92" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint4" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[5]" valueReference="93" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint5" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[6]" valueReference="94" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint6" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kd_joint[7]" valueReference="95" description="Joint damping of the joint-space laws 0, 1 and of law 3, joint joint7" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="kp_null" valueReference="96" description="Posture stiffness of the nullspace task" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="100000000" start="10"/>
    </ScalarVariable>
    <ScalarVariable name="kd_null" valueReference="97" description="Posture damping of the nullspace task" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" max="1000000" start="5"/>
    </ScalarVariable>
    <ScalarVariable name="null_projector" valueReference="98" description="Nullspace projector: 0 dynamically consistent, 1 kinematic" causality="parameter" variability="tunable" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="tau_null_max" valueReference="99" description="Largest component of the projected nullspace torque (1.7976931348623157e308: no clamp)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="20"/>
    </ScalarVariable>
    <ScalarVariable name="dls_sigma_threshold" valueReference="100" description="Smallest singular value of the task Jacobian below which damped least squares damps" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" start="0.04"/>
    </ScalarVariable>
    <ScalarVariable name="dls_lambda_max" valueReference="101" description="Damped-least-squares damping at sigma_min = 0" causality="parameter" variability="tunable" initial="exact">
      <Real min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[1]" valueReference="102" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="87"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[2]" valueReference="103" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="87"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[3]" valueReference="104" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="87"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[4]" valueReference="105" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint4" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="87"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[5]" valueReference="106" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint5" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[6]" valueReference="107" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint6" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="tau_max[7]" valueReference="108" description="Torque saturation (default: URDF effort limit; 1.7976931348623157e308: none), joint joint7" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m" min="0" start="12"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[1]" valueReference="109" description="Torque-rate limit (1.7976931348623157e308: none), joint joint1" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[2]" valueReference="110" description="Torque-rate limit (1.7976931348623157e308: none), joint joint2" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[3]" valueReference="111" description="Torque-rate limit (1.7976931348623157e308: none), joint joint3" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[4]" valueReference="112" description="Torque-rate limit (1.7976931348623157e308: none), joint joint4" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[5]" valueReference="113" description="Torque-rate limit (1.7976931348623157e308: none), joint joint5" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[6]" valueReference="114" description="Torque-rate limit (1.7976931348623157e308: none), joint joint6" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="tau_rate_max[7]" valueReference="115" description="Torque-rate limit (1.7976931348623157e308: none), joint joint7" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/s" min="0" start="1.7976931348623157e308"/>
    </ScalarVariable>
    <ScalarVariable name="err_clip_pos" valueReference="116" description="Largest position error fed to the law" causality="parameter" variability="tunable" initial="exact">
      <Real unit="m" min="0" start="0.2"/>
    </ScalarVariable>
    <ScalarVariable name="err_clip_ori" valueReference="117" description="Largest orientation error fed to the law" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" min="0" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="gravity_comp" valueReference="118" description="Add the gravity compensation g(q)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="coriolis_comp" valueReference="119" description="Add the Coriolis/centrifugal compensation c(q, dq)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="joint_limit_gain" valueReference="120" description="Stiffness of the repulsion near joint position limits (0: off)" causality="parameter" variability="tunable" initial="exact">
      <Real unit="N.m/rad" min="0" max="100000000" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="joint_limit_margin" valueReference="121" description="Distance from a joint limit where the repulsion starts" causality="parameter" variability="tunable" initial="exact">
      <Real unit="rad" min="0" start="0.1"/>
    </ScalarVariable>
    <ScalarVariable name="use_q_null_input" valueReference="122" description="Posture target from the q_null inputs (true) or q at the first step (false)" causality="parameter" variability="tunable" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="tau[1]" valueReference="123" description="Joint torque command, joint joint1" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[2]" valueReference="124" description="Joint torque command, joint joint2" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[3]" valueReference="125" description="Joint torque command, joint joint3" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[4]" valueReference="126" description="Joint torque command, joint joint4" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[5]" valueReference="127" description="Joint torque command, joint joint5" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[6]" valueReference="128" description="Joint torque command, joint joint6" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="tau[7]" valueReference="129" description="Joint torque command, joint joint7" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="p[1]" valueReference="130" description="Measured tip position p(q) in the base frame, task axis x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[2]" valueReference="131" description="Measured tip position p(q) in the base frame, task axis y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p[3]" valueReference="132" description="Measured tip position p(q) in the base frame, task axis z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="quat[1]" valueReference="133" description="Measured tip orientation quaternion (w, x, y, z), w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[2]" valueReference="134" description="Measured tip orientation quaternion (w, x, y, z), w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[3]" valueReference="135" description="Measured tip orientation quaternion (w, x, y, z), w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat[4]" valueReference="136" description="Measured tip orientation quaternion (w, x, y, z), w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="p_ref[1]" valueReference="137" description="Reference position used at this communication point, task axis x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_ref[2]" valueReference="138" description="Reference position used at this communication point, task axis y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="p_ref[3]" valueReference="139" description="Reference position used at this communication point, task axis z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[1]" valueReference="140" description="Reference orientation (w, x, y, z) used at this communication point, w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[2]" valueReference="141" description="Reference orientation (w, x, y, z) used at this communication point, w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[3]" valueReference="142" description="Reference orientation (w, x, y, z) used at this communication point, w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="quat_ref[4]" valueReference="143" description="Reference orientation (w, x, y, z) used at this communication point, w &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="err_pos" valueReference="144" description="Position error |p_ref - p| before clipping" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="err_ori" valueReference="145" description="Rotation angle between reference and measured orientation, before clipping" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="sigma_min" valueReference="146" description="Smallest singular value of the selected task Jacobian" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="147" description="Torque saturation or the torque-rate limit was active" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="status" valueReference="148" description="0 ok; 1 non-finite input, 2 zero quaternion, 3 invalid parameter, 4 mass matrix not positive definite, 5 task inertia singular, 6 bad time step, 7 non-finite model term (tau then holds the last good torque)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="131" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="133" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="134" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="135" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="136" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="137" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="138" dependencies="1 2 3 4 5 6 7 15 16 17"/>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 15 16 17"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 15 16 17"/>
      <Unknown index="141" dependencies="1 2 3 4 5 6 7 18 19 20 21"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 7 18 19 20 21"/>
      <Unknown index="143" dependencies="1 2 3 4 5 6 7 18 19 20 21"/>
      <Unknown index="144" dependencies="1 2 3 4 5 6 7 18 19 20 21"/>
      <Unknown index="145" dependencies="1 2 3 4 5 6 7 15 16 17"/>
      <Unknown index="146" dependencies="1 2 3 4 5 6 7 18 19 20 21"/>
      <Unknown index="147" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="148" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
      <Unknown index="149" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="124" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="125" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="126" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="127" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="128" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="129" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="130" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="131" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="132" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="133" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="134" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="135" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="136" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="137" dependencies="1 2 3 4 5 6 7"/>
      <Unknown index="138" dependencies="1 2 3 4 5 6 7 15 16 17 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="139" dependencies="1 2 3 4 5 6 7 15 16 17 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="140" dependencies="1 2 3 4 5 6 7 15 16 17 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="141" dependencies="1 2 3 4 5 6 7 18 19 20 21 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="142" dependencies="1 2 3 4 5 6 7 18 19 20 21 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="143" dependencies="1 2 3 4 5 6 7 18 19 20 21 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="144" dependencies="1 2 3 4 5 6 7 18 19 20 21 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="145" dependencies="1 2 3 4 5 6 7 15 16 17 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="146" dependencies="1 2 3 4 5 6 7 18 19 20 21 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="147" dependencies="1 2 3 4 5 6 7 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="148" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
      <Unknown index="149" dependencies="1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 40 41 42 43 44 45 46 47 48 49 50 51 52 53 54 55 56 57 58 59 60 61 62 63 64 65 66 67 68 69 70 71 72 73 74 75 76 77 78 79 80 81 82 83 84 85 86 87 88 89 90 91 92 93 94 95 96 97 98 99 100 101 102 103 104 105 106 107 108 109 110 111 112 113 114 115 116 117 118 119 120 121 122 123"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
