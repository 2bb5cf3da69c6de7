<mujoco model="suture">
  <compiler angle="radian"/>

  <option timestep="0.001" impratio="100" integrator="discrete" cone="elliptic"/>

  <size nkey="1"/>

  <statistic extent="0.15" center="0 0 0.02"/>

  <default>
    <default class="suture/main"/>
  </default>

  <worldbody>
    <light name="top" pos="0 -0.3 0.6" dir="0 0.410365 -0.911922"/>
    <body name="tissue">
      <geom name="tissue_pad" size="0.06 0.06 0.005" pos="0 0 -0.005" type="box" contype="2" conaffinity="3" rgba="0.85 0.55 0.5 1"/>
    </body>
    <body name="suture/thread_0" pos="0.053 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_1" pos="0.051125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_2" pos="0.04925 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_3" pos="0.047375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_4" pos="0.0455 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_5" pos="0.043625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_6" pos="0.04175 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_7" pos="0.039875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_8" pos="0.038 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_9" pos="0.036125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_10" pos="0.03425 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_11" pos="0.032375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_12" pos="0.0305 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_13" pos="0.028625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_14" pos="0.02675 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_15" pos="0.024875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_16" pos="0.023 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_17" pos="0.021125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_18" pos="0.01925 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_19" pos="0.017375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_20" pos="0.0155 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_21" pos="0.013625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_22" pos="0.01175 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_23" pos="0.009875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_24" pos="0.008 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_25" pos="0.006125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_26" pos="0.00425 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_27" pos="0.002375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_28" pos="0.0005 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_29" pos="-0.001375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_30" pos="-0.00325 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_31" pos="-0.005125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_32" pos="-0.007 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_33" pos="-0.008875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_34" pos="-0.01075 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_35" pos="-0.012625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_36" pos="-0.0145 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_37" pos="-0.016375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_38" pos="-0.01825 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_39" pos="-0.020125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_40" pos="-0.022 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_41" pos="-0.023875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_42" pos="-0.02575 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_43" pos="-0.027625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_44" pos="-0.0295 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_45" pos="-0.031375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_46" pos="-0.03325 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_47" pos="-0.035125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_48" pos="-0.037 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_49" pos="-0.038875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_50" pos="-0.04075 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_51" pos="-0.042625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_52" pos="-0.0445 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_53" pos="-0.046375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_54" pos="-0.04825 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_55" pos="-0.050125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_56" pos="-0.052 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_57" pos="-0.053875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_58" pos="-0.05575 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_59" pos="-0.057625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_60" pos="-0.0595 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_61" pos="-0.061375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_62" pos="-0.06325 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_63" pos="-0.065125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_64" pos="-0.067 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_65" pos="-0.068875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_66" pos="-0.07075 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_67" pos="-0.072625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_68" pos="-0.0745 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_69" pos="-0.076375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_70" pos="-0.07825 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_71" pos="-0.080125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_72" pos="-0.082 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_73" pos="-0.083875 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_74" pos="-0.08575 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_75" pos="-0.087625 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_76" pos="-0.0895 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_77" pos="-0.091375 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_78" pos="-0.09325 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_79" pos="-0.095125 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_80" pos="-0.097 0 0.0004" gravcomp="0.9">
      <inertial pos="0 0 0" mass="0.000246914" diaginertia="4.11523e-09 4.11523e-09 4.11523e-09"/>
      <joint type="slide" axis="1 0 0"/>
      <joint type="slide" axis="0 1 0"/>
      <joint type="slide"/>
    </body>
    <body name="suture/thread_twist_0">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_0" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_1">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_1" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_2">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_2" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_3">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_3" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_4">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_4" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_5">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_5" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_6">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_6" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_7">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_7" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_8">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_8" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_9">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_9" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_10">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_10" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_11">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_11" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_12">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_12" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_13">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_13" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_14">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_14" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_15">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_15" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_16">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_16" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_17">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_17" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_18">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_18" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_19">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_19" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_20">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_20" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_21">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_21" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_22">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_22" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_23">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_23" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_24">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_24" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_25">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_25" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_26">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_26" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_27">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_27" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_28">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_28" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_29">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_29" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_30">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_30" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_31">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_31" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_32">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_32" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_33">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_33" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_34">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_34" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_35">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_35" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_36">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_36" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_37">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_37" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_38">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_38" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_39">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_39" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_40">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_40" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_41">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_41" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_42">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_42" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_43">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_43" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_44">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_44" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_45">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_45" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_46">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_46" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_47">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_47" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_48">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_48" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_49">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_49" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_50">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_50" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_51">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_51" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_52">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_52" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_53">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_53" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_54">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_54" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_55">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_55" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_56">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_56" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_57">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_57" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_58">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_58" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_59">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_59" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_60">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_60" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_61">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_61" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_62">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_62" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_63">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_63" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_64">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_64" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_65">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_65" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_66">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_66" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_67">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_67" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_68">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_68" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_69">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_69" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_70">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_70" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_71">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_71" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_72">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_72" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_73">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_73" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_74">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_74" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_75">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_75" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_76">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_76" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_77">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_77" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist_78">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist_78" axis="1 0 0"/>
    </body>
    <body name="suture/thread_twist">
      <inertial pos="0 0 0" mass="1e-09" diaginertia="1e-09 1e-09 1e-09"/>
      <joint name="suture/thread_twist" axis="1 0 0"/>
    </body>
    <body name="suture/needle" pos="-0.097 0 0.0004" quat="0 0 0 1">
      <joint name="suture/needle" type="free"/>
      <geom name="suture/needle_0" size="0.0004 0.00165598" pos="0.00162416 0.000323065 0" quat="0.707107 0.13795 -0.69352 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <geom name="suture/needle_1" size="0.0004 0.00165598" pos="0.00462521 0.00156614 0" quat="0.707107 0.392847 -0.587938 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <geom name="suture/needle_2" size="0.0004 0.00165598" pos="0.00692212 0.00386305 0" quat="0.707107 0.587938 -0.392847 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <geom name="suture/needle_3" size="0.0004 0.00165598" pos="0.0081652 0.0068641 0" quat="0.707107 0.69352 -0.13795 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <geom name="suture/needle_4" size="0.0004 0.00165598" pos="0.0081652 0.0101124 0" quat="0.707107 0.69352 0.13795 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <geom name="suture/needle_5" size="0.0004 0.00165598" pos="0.00692212 0.0131135 0" quat="0.707107 0.587938 0.392847 0" type="capsule" contype="2" conaffinity="2" rgba="0.75 0.75 0.8 1" density="8000"/>
      <site name="suture/needle_grasp" size="0.0006" pos="0.00686715 0.00349899 0"/>
      <site name="suture/needle_tip" size="0.0005" pos="0.00600211 0.0144904 0"/>
    </body>
  </worldbody>

  <deformable>
    <flex name="suture/thread" dim="1" radius="0.0004" rgba="0.15 0.25 0.75 1" body="suture/thread_0 suture/thread_1 suture/thread_2 suture/thread_3 suture/thread_4 suture/thread_5 suture/thread_6 suture/thread_7 suture/thread_8 suture/thread_9 suture/thread_10 suture/thread_11 suture/thread_12 suture/thread_13 suture/thread_14 suture/thread_15 suture/thread_16 suture/thread_17 suture/thread_18 suture/thread_19 suture/thread_20 suture/thread_21 suture/thread_22 suture/thread_23 suture/thread_24 suture/thread_25 suture/thread_26 suture/thread_27 suture/thread_28 suture/thread_29 suture/thread_30 suture/thread_31 suture/thread_32 suture/thread_33 suture/thread_34 suture/thread_35 suture/thread_36 suture/thread_37 suture/thread_38 suture/thread_39 suture/thread_40 suture/thread_41 suture/thread_42 suture/thread_43 suture/thread_44 suture/thread_45 suture/thread_46 suture/thread_47 suture/thread_48 suture/thread_49 suture/thread_50 suture/thread_51 suture/thread_52 suture/thread_53 suture/thread_54 suture/thread_55 suture/thread_56 suture/thread_57 suture/thread_58 suture/thread_59 suture/thread_60 suture/thread_61 suture/thread_62 suture/thread_63 suture/thread_64 suture/thread_65 suture/thread_66 suture/thread_67 suture/thread_68 suture/thread_69 suture/thread_70 suture/thread_71 suture/thread_72 suture/thread_73 suture/thread_74 suture/thread_75 suture/thread_76 suture/thread_77 suture/thread_78 suture/thread_79 suture/thread_80" element="0 1 1 2 2 3 3 4 4 5 5 6 6 7 7 8 8 9 9 10 10 11 11 12 12 13 13 14 14 15 15 16 16 17 17 18 18 19 19 20 20 21 21 22 22 23 23 24 24 25 25 26 26 27 27 28 28 29 29 30 30 31 31 32 32 33 33 34 34 35 35 36 36 37 37 38 38 39 39 40 40 41 41 42 42 43 43 44 44 45 45 46 46 47 47 48 48 49 49 50 50 51 51 52 52 53 53 54 54 55 55 56 56 57 57 58 58 59 59 60 60 61 61 62 62 63 63 64 64 65 65 66 66 67 67 68 68 69 69 70 70 71 71 72 72 73 73 74 74 75 75 76 76 77 77 78 78 79 79 80">
      <contact friction="0.3" solref="0.002" solimp="0.99 0.999 0.0001"/>
      <elasticity young="1000000" poisson="0.3" damping="0.1"/>
    </flex>
  </deformable>

  <equality>
    <flex flex="suture/thread" solref="0.001" solimp="0.999 0.9999 0.0001"/>
    <connect name="suture/swage_80" body1="suture/needle" body2="suture/thread_80" anchor="0 0 0" solref="0.001" solimp="0.999 0.9999 0.0001"/>
    <connect name="suture/swage_79" body1="suture/needle" body2="suture/thread_79" anchor="-0.001875 0 0" solref="0.001" solimp="0.999 0.9999 0.0001"/>
    <connect name="suture/anchor_27" body1="suture/thread_27" body2="tissue" anchor="0 0 0" solref="0.001" solimp="0.999 0.9999 0.0001"/>
    <connect name="suture/anchor_28" body1="suture/thread_28" body2="tissue" anchor="0 0 0" solref="0.001" solimp="0.999 0.9999 0.0001"/>
    <connect name="suture/anchor_29" body1="suture/thread_29" body2="tissue" anchor="0 0 0" solref="0.001" solimp="0.999 0.9999 0.0001"/>
  </equality>

  <keyframe>
    <key name="start" qpos="0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 3.62083e-05 0.000129588 0 0.000302498 0.00109265 0 0.000548424 0.00202091 0 0.000780564 0.00292455 0 0.000992479 0.00379031 0 0.00117941 0.00460626 0 0.00134003 0.00536531 0 0.00147318 0.00605892 0 0.00157807 0.00667675 0 0.00165463 0.00720628 0 0.00170399 0.0076324 0 0.00172931 0.00793708 0 0.00173688 0.00809939 0 0.00173758 0.00809618 0 0.00174836 0.007904 0 0.00179293 0.00750274 0 0.00190045 0.00688064 0 0.0021015 0.0060388 0 0.00242207 0.00499244 0 0.00287875 0.00376764 0 0.00347721 0.00239543 0 0.00421409 0.000906171 0 0.00508032 -0.000673768 0 0.00606416 -0.00232305 0 0.00715332 -0.00402513 0 0.00833607 -0.00576745 0 0.0096018 -0.00754054 0 0.0109412 -0.00933728 0 0.0123461 -0.0111523 0 0.0138095 -0.0129815 0 0.0153252 -0.0148217 3.52707e-06 0.0168813 -0.0166328 0.000327857 0.0185032 -0.0182012 0.00129705 0.0202228 -0.0192579 0.00282454 0.0220243 -0.0198044 0.00461166 0.0238758 -0.0199933 0.00647507 0.02575 -0.02 0.00835 0.027625 -0.02 0.010225 0.0295 -0.02 0.0121 0.031375 -0.02 0.013975 0.03325 -0.02 0.01585 0.035125 -0.02 0.017725 0.037 -0.02 0.0196 0.038875 -0.02 0.021475 0.04075 -0.02 0.02335 0.042625 -0.02 0.025225 0.0445 -0.02 0.0271 0.046375 -0.02 0.028975 0.04825 -0.02 0.03085 0.050125 -0.02 0.032725 0.052 -0.02 0.0346 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 0 -0.045 -0.02 0.035 0 0.707107 0 0.707107"/>
  </keyframe>
</mujoco>
