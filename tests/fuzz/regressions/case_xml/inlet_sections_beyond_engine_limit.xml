<?xml version="1.0" encoding="UTF-8"?>
<!-- A regular linear wave (Eqs. 14-15) with no current, in the geometry of the paper's test 1
     (d = 0.66 m, T = 2 s, L = 4.52 m; 12 m of flume followed by a 6 m damping zone acting on both
     velocity components, beta = 10, paper Section 3.3) but of small steepness (H/L = 0.022, ka = 0.07) so that
     linear theory is the reference. Coarse by default (d/dp = 11) for the test suite; refine with
     set particles.dp=0.03 or 0.02. -->
<case name="regular_linear_wave" version="1">
  <description>Linear regular wave H = 0.1 m, T = 2 s, d = 0.66 m; 12 m domain + 6 m damping.</description>
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.06"/>
  <physics eos="morris" boundary="mdbc"/>
  <geometry kind="flume" length="18" depth="0.66" height="1.32"/>
  <waves kind="regular" order="1" height="0.1" period="2"/>
  <open_boundary buffer_layers="8" inlet_heights="3" inlet_sections="17"/>
  <damping x0="12" x1="18" beta="10" components="xz"/>
  <run t_end="20" dt_out="0.05"/>
  <gauges>
    <gauge name="eta_x3" x="3" kind="eta"/>
    <gauge name="eta_mid" x="6" kind="eta"/>
    <gauge name="eta_x9" x="9" kind="eta"/>
    <gauge name="vel_mid" x="6" z="0.33" kind="velocity"/>
  </gauges>
</case>
