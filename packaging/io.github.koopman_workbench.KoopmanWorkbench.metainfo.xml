<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata of the desktop application (checked by `appstreamcli validate` in the
     package_metainfo test). The id is reverse-DNS; the desktop file it launches is named by
     the launchable. -->
<component type="desktop-application">
  <id>io.github.koopman_workbench.KoopmanWorkbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <project_license>GPL-3.0-or-later</project_license>
  <name>Koopman Workbench</name>
  <summary>Data-driven Koopman models of soft robots</summary>
  <description>
    <p>
      Koopman Workbench turns recorded input/output data of a nonlinear system, above all a
      pneumatic soft robot, into linear models in a lifted space. It fits Koopman linear,
      bilinear and nonlinear models by extended dynamic mode decomposition on five families
      of basis functions, compares them with a subspace-identified state-space model, and
      scores every model by how well its free run reproduces the training and the held-out
      test data.
    </p>
    <p>
      It sweeps every basis, model and degree and writes the tables and figures of a report,
      records new runs live from a rig over a serial line, and accepts basis and model
      families written by others as plugins.
    </p>
  </description>
  <launchable type="desktop-id">koopman-workbench.desktop</launchable>
  <provides>
    <binary>koopman-workbench</binary>
    <binary>koopman-cli</binary>
  </provides>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <keywords>
    <keyword>Koopman</keyword>
    <keyword>EDMD</keyword>
    <keyword>system identification</keyword>
    <keyword>soft robot</keyword>
  </keywords>
  <developer_name>Koopman Workbench developers</developer_name>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-17"/>
  </releases>
</component>
