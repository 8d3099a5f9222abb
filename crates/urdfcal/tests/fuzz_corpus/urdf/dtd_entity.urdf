<?xml version="1.0"?>
<!DOCTYPE robot [
<!ENTITY e "0 0 1">
]>
<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="revolute"><parent link="a"/><child link="b"/><origin xyz="&e;"/><axis xyz="&e;"/></joint></robot>
