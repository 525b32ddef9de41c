<?xml version="1.0" encoding="UTF-8"?>
<!-- Still water at rest in a closed tank: the hydrostatic check of the engine and of the gauges. -->
<case name="still_water" version="1">
  <description>2 m x 0.5 m of water at rest in a tank with walls 0.8 m high; mDBC walls and bed.</description>
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.02"/>
  <physics boundary="mdbc" eos="morris"/>
  <geometry kind="tank" length="2.0" depth="0.5" height="0.8"/>
  <run rho_max_ratio="1e306" t_end="2.0" dt_out="0.05"/>
  <gauges>
    <gauge name="eta_mid" x="1.0" kind="eta"/>
    <gauge name="u_mid" x="1.0" z="0.25" kind="velocity"/>
  </gauges>
</case>
