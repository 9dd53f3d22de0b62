# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# gr1x example: the restaurant of the open-world paper (Example 3). Calls
# from the tables correspond to the tables, through a memory group that
# remembers each call until its table is served.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
serve, 1

CompileOptions:
convexify: True
parser: structured
fastslow: False
decompose: True
use_region_bit_encoding: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions
pending1
pending2
pending3

RegionFile: # Relative path of region description file
restaurant.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
call1, 1
call2, 1
call3, 1


======== SPECIFICATION ========

Spec: # Specification in structured English
Group Calls is call1, call2, call3
Group Pending is pending1, pending2, pending3
Group Tables is table1, table2, table3
Calls correspond to Pending
Pending correspond to Tables

Env starts with false
Robot starts in kitchen with false

# Remember each call until the robot serves at its table.
each Pending is set on the corresponding Call and reset on the corresponding Table and serve

# Serve only at tables; answer every call.
If you are not in any Tables then do not serve
Infinitely often not each Pending
If you are sensing any Calls then go to the corresponding Tables

# Fetch food from the kitchen.
Visit kitchen
