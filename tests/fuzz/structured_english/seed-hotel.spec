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
fuzz.regions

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

%%%% regions %%%%
# This is a region definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Note that all values are separated by *tabs*.
# gr1x example: a small hotel floor (paper Example 2).

Background: # Relative path of background image file
None

CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)

Obstacles: # Names of regions to treat as obstacles
pillar

Regions: # Name, Type, Pos X, Pos Y, Width, Height, Color R, Color G, Color B, Vertices (x1, y1, x2, y2, ...)
boundary	rect	0	0	400	300	0	0	255
lobby	rect	0	200	150	100	255	0	0
hall	rect	0	100	400	100	0	255	0
room1	rect	0	0	130	100	255	255	0
room2	rect	130	0	140	100	255	255	0
room3	rect	270	0	130	100	255	255	0
pillar	rect	300	220	40	40	128	128	128

Thumbnail: # Relative path of image file that has region shapes overlayed on background image
None

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)
lobby	hall	0	200	150	200
hall	room1	0	100	130	100
hall	room2	130	100	270	100
hall	room3	270	100	400	100
lobby	boundary	0	300	150	300
hall	pillar	300	200	340	200
