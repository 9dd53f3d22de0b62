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
Robot starts in r1
Group Offices is r1, r2
Visit r3
If you are sensing fire then do alarm
Always not (r1 and alarm)

%%%% regions %%%%
Regions:
r1	rect
r2	rect
r3	rect
Transitions:
r1	r2
r2	r3
