===== SETTINGS =====

RegionFile:
fuzz.regions

Sensors:
fire, 1
person, 0

Actions:
alarm, 1

Customs:
carrying

===== SPECIFICATION =====

Spec:
Group Letters is empty
Group Offices is empty
Letters correspond to Offices
If you are sensing fire then add to group Letters

%%%% regions %%%%
Regions:
r1	rect
r2	rect
r3	rect
Transitions:
r1	r2
r2	r3
