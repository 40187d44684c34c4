<?xml version="1.0" encoding="UTF-8" standalone="no" ?>
<!-- SPDX-License-Identifier: GPL-3.0-or-later -->
<package format="1" xmlns="https://wiki.freecad.org/Package_Metadata">
  <name>DNurbs</name>
  <description>Dynamic NURBS (Terzopoulos and Qin, 1994): physics-based curves and surfaces that are
    sculpted with forces, springs and constraints and relaxed to equilibrium, as parametric Part features.</description>
  <version>0.1.0</version>
  <date>2026-12-13</date>
  <maintainer email="maintainers@users.noreply.dnurbs.example">DNurbs maintainers</maintainer>
  <license file="LICENSE">GPL-3.0-or-later</license>
  <!-- placeholder until the project is published: the Addon Manager requires a repository url -->
  <url type="repository" branch="main">https://github.com/dnurbs/DNurbs</url>
  <icon>resources/icons/DNurbsWorkbench.svg</icon>
  <freecadmin>0.20.0</freecadmin>
  <tag>NURBS</tag>
  <tag>surfaces</tag>
  <tag>physics</tag>
  <content>
    <workbench>
      <name>DNurbs</name>
      <classname>DNurbsWB</classname>
      <subdirectory>./</subdirectory>
      <icon>resources/icons/DNurbsWorkbench.svg</icon>
      <freecadmin>0.20.0</freecadmin>
    </workbench>
  </content>
</package>
