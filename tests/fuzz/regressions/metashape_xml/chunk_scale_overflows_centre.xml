<?xml version="1.0" encoding="UTF-8"?>
<document version="1.5.0">
  <chunk label="Chunk 1">
    <sensors next_id="2">
      <sensor id="0" label="cam" type="frame"><resolution width="400" height="300"/>
        <calibration type="frame" class="adjusted"><resolution width="400" height="300"/>
          <f>350</f><cx>3.5</cx><cy>-2.25</cy><k1>0.01</k1><k2>-0.002</k2><k3>0.0003</k3><p1>0.0004</p1><p2>-0.0005</p2></calibration>
      </sensor>
      <sensor id="1" label="pano" type="spherical"><resolution width="2048" height="1024"/></sensor>
    </sensors>
    <cameras>
      <camera id="0" sensor_id="0" label="a.jpg"><transform>1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</transform></camera>
      <group id="0" label="Group &amp; co" type="folder">
        <camera id="1" sensor_id="0" label="b.jpg"><transform>0 -1 0 1 1 0 0 2 0 0 1 3 0 0 0 1</transform></camera>
        <camera id="2" sensor_id="1" label="pano"><transform>1 0 0 4 0 1 0 8 0 0 1 12 0 0 0 1</transform></camera>
      </group>
      <camera id="3" sensor_id="0" label="lost.jpg"/>
    </cameras>
    <transform><rotation>1 0 0 0 1 0 0 0 1</rotation><translation>100 -20 5</translation><scale>1e308</scale></transform>
  </chunk>
</document>
