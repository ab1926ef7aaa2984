<?xml version="1.0" encoding="UTF-8"?>
<component type="desktop-application">
  <id>org.imutrace.imutrace</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>LicenseRef-proprietary</project_license>
  <name>imutrace</name>
  <summary>Trustworthy 3D trajectories from the logs of a small IMU</summary>
  <developer_name>imutrace developers</developer_name>
  <description>
    <p>
      imutrace is a workbench for researchers who put a MetaWear IMU inside a pneumatic-conveying
      pipe, where it travels with the particles, and who need to know where it went, how fast and
      what forces it felt.
    </p>
    <p>
      It imports MetaWear/MetaBase exports and generic CSV files with a timing-health report,
      calibrates the sensors, finds the phases of a trial, and reconstructs its attitude and
      trajectory with an error-state Kalman filter and smoother that use rests, magnets along the
      path, the pipe's walls and its exit, with a standard deviation on every estimate. Charts,
      a 3D view of the trajectory in its pipe and exports for publications are included, and
      imutrace-cli does the same without a display.
    </p>
  </description>
  <launchable type="desktop-id">org.imutrace.imutrace.desktop</launchable>
  <categories>
    <category>Science</category>
    <category>Physics</category>
  </categories>
  <provides>
    <binary>imutrace</binary>
    <binary>imutrace-cli</binary>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-18"/>
  </releases>
</component>
