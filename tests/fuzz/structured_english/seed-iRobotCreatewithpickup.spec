# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
sing, 0
pickup, 1
drop, 1
blink, 0
goToMarker, 1

CompileOptions:
convexify: True
parser: structured
fastslow: False
decompose: True
use_region_bit_encoding: True

CurrentConfigName:
baiscSim

Customs: # List of custom propositions
carrying_marker
searchmode
retrievemode
confirmationmode

RegionFile: # Relative path of region description file
fuzz.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
bump_right, 0
bump_left, 0
wheelDrop_right, 0
wheelDrop_left, 0
wheelDrop_caster, 0
wall, 0
virtual_wall, 0
cliff_left, 0
cliff_right, 0
cliffFront_left, 0
cliffFront_right, 0
button_play, 0
button_advance, 0
markersNearBy, 1
hasArrived, 1
confirm, 1
abort, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
Bathroom = p8
LivingRoom = p4
MasterBedroom = p3
DiningRoom = p6
Bedroom = p7
TrashCan = p2
others = p9, p10, p11
Kitchen = p5

Spec: # Specification in structured English
group rooms is Bedroom,Kitchen,DiningRoom,LivingRoom,MasterBedroom,Bathroom
environment starts with not confirm and not abort
robot starts with searchmode and not carrying_marker and not confirmationmode and not retrievemode and not pickup and not drop and not goToMarker

# search mode
searchmode is set on (retrievemode and drop) or (abort and confirmationmode) and reset on (markersNearBy and any rooms and not carrying_marker and not goToMarker and not abort )

if you are activating searchmode then visit all rooms
if you are activating searchmode and not carrying_marker then always not TrashCan

# confirmation mode
confirmationmode is set on (searchmode and markersNearBy and any rooms and not carrying_marker and not goToMarker and not abort ) and reset on abort or confirm
if you are activating confirmationmode then stay there
if you are sensing (abort and confirmationmode) then stay there

# retrieve mode
retrievemode is set on (confirmationmode and confirm) and reset on drop

do goToMarker if and only if you are activating retrievemode and you are not sensing hasArrived and you are not activating carrying_marker
do pickup if and only if you are activating retrievemode and you are sensing hasArrived  and you are not activating carrying_marker

do drop if and only if you are activating carrying_marker and you are in TrashCan
if you are activating carrying_marker then visit TrashCan
carrying_marker is set on pickup and reset on drop


%%%% regions %%%%
# This is a region definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Note that all values are separated by *tabs*.

Background: # Relative path of background image file
None

CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)
origin	4
r4	2

Obstacles: # Names of regions to treat as obstacles

Regions: # Name, Type, Pos X, Pos Y, Width, Height, Color R, Color G, Color B, Vertices (x1, y1, x2, y2, ...)
r7	poly	345	115	151	139	0	0	255	0	0	151	0	151	139	57	122	55	122
origin	poly	147	115	253	153	0	255	0	198	0	253	122	198	153	0	153	0	0
r1	poly	147	268	198	98	204	50	50	198	0	169	98	0	98	0	0
r3	poly	316	366	162	122	0	255	0	0	0	159	12	162	122	0	122
r5	poly	496	254	187	88	255	255	0	0	0	187	0	187	88	26	88
r4	poly	475	342	208	146	255	255	0	47	0	208	0	208	146	3	146	0	36
r2	rect	147	366	169	122	255	255	0
r6	rect	496	115	187	139	255	255	0
center	poly	316	237	206	141	204	50	50	29	31	84	0	86	0	180	17	206	105	159	141	0	129
boundary	poly	147	115	536	373	0	0	255	0	251	0	153	0	0	198	0	349	0	536	0	536	139	536	227	536	373	331	373	169	373	0	373

Thumbnail: # Relative path of image file that has region shapes overlayed on background image
iRobotCreatewithpickup_simbg.png

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)
r7	origin	345	115	400	237
r7	r6	496	115	496	254
r7	center	402	237	496	254	400	237	402	237
r7	boundary	345	115	496	115
origin	r1	147	268	345	268
origin	center	345	268	400	237
origin	boundary	147	115	345	115	147	115	147	268
r1	r2	147	366	316	366
r1	center	316	366	345	268
r1	boundary	147	268	147	366
r3	r4	475	378	478	488
r3	r2	316	366	316	488
r3	center	316	366	475	378
r3	boundary	316	488	478	488
r5	r4	522	342	683	342
r5	r6	496	254	683	254
r5	center	496	254	522	342
r5	boundary	683	254	683	342
r4	center	475	378	522	342
r4	boundary	478	488	683	488	683	342	683	488
r2	boundary	147	366	147	488	147	488	316	488
r6	boundary	683	115	683	254	496	115	683	115

