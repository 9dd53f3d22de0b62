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
Robot starts in r9
Visiit r3

%%%% regions %%%%
Regions:
r1	rect
r2	rect
r3	rect
Transitions:
r1	r2
r2	r3
