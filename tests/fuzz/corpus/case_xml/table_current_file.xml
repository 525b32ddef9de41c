<?xml version="1.0" encoding="UTF-8"?>
<case name="tab" version="1">
  <constants g="9.81" rho0="1000" c0_coef="10"/>
  <particles dp="0.1"/>
  <geometry kind="flume" length="2" depth="1.0" height="2"/>
  <current kind="table" file="prof.csv"/>
  <run t_end="0.5" dt_out="0.1"/>
</case>
