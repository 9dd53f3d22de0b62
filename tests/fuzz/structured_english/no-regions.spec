===== SETTINGS =====


Sensors:
fire, 1
person, 0

Actions:
alarm, 1

Customs:
carrying

===== SPECIFICATION =====

Spec:
Always fire
