# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# gr1x example: the hotel of the open-world paper (Example 2). Occupancy
# sensors say which rooms have guests; the robot cleans each free room,
# never enters an occupied one, reports a full hotel and waits in the lobby
# when every room is free.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
clean, 1
full, 1
vacuum_loud, 0

CompileOptions:
convexify: True
parser: structured
fastslow: False
decompose: True
use_region_bit_encoding: True

CurrentConfigName:
basicsim

Customs: # List of custom propositions

RegionFile: # Relative path of region description file
hotel.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
occupied1, 1
occupied2, 1
occupied3, 1
smoke, 0


======== SPECIFICATION ========

Spec: # Specification in structured English
Group Rooms is room1, room2, room3
Group Occupancy is occupied1, occupied2, occupied3
Rooms correspond to Occupancy

Env starts with false
Robot starts in lobby with false

# Guests go out from time to time: every room is free infinitely often.
Infinitely often not any Occupancy

# Never be in an occupied room.
If you are sensing the corresponding Occupancy then always not each Room

# Clean each room (when it is free), clean only inside rooms.
Visit each Room unless you are sensing the corresponding Occupancy
Do clean if and only if you are in any Rooms

# Report a full hotel; wait in the lobby when no room is occupied.
Do full if and only if you are sensing all Occupancy
If you are not sensing any Occupancy then visit lobby
