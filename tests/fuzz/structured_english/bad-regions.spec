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
Visit r1

%%%% regions %%%%
[{"name": 1e999}]