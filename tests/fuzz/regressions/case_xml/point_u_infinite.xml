<?xml version="1.0" encoding="UTF-8"?>
<case name="pts" version="1">
  <particles dp="0.1" coefh="1.5"/>
  <physics eos="tait" boundary="dbc"/>
  <geometry kind="flume" length="2" depth="1.0" height="2"/>
  <current kind="table">
    <point z="-1.0" u="0.0"/>
    <point z="-0.5" u="-INF"/>
    <point z="0.0" u="0.2"/>
  </current>
  <damping x0="1.0" x1="2.0" beta="300" components="z"/>
  <run t_end="0.5" dt_out="0.1" output_fields="id,type,x,z,vx,vz,rho"/>
  <gauges>
    <gauge name="g1" x="0.5"/>
    <gauge name="v1" x="1.0" kind="velocity" z="0.5"/>
  </gauges>
</case>
