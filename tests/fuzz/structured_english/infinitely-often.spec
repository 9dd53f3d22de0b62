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
Infinitely often not fire
If you were in r1 then do not carrying
After each time you activate alarm, visit r2

%%%% regions %%%%
Regions:
r1	rect
r2	rect
r3	rect
Transitions:
r1	r2
r2	r3
