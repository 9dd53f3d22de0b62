# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
pickup, 1
drop, 1

CompileOptions:
convexify: True
parser: structured
fastslow: False
decompose: True

CurrentConfigName:
simulation

Customs: # List of custom propositions
left_full
right_full
delivered_r1
delivered_r2

RegionFile: # Relative path of region description file
fuzz.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
others = p5, p6, p7, p8, p9, p10, p11, p12, p13, p14, p15, p16
r1 = p3
r2 = p2
kitchen = p4

Spec: # Specification in structured English
robot starts with false

delivered_r1 is set on r1 and drop and reset on false
delivered_r2 is set on r2 and drop and reset on false

infinitely often delivered_r1 and delivered_r2

if you are not activating right_full or left_full then do not drop
if you are activating right_full and left_full then do not pickup

# give priority to the left side for both pickup and drop
left_full is set on pickup and not left_full and reset on drop and left_full
right_full is set on pickup and left_full and reset on drop and not left_full

if you were activating pickup then stay there

if you are not in kitchen then do not pickup


%%%% regions %%%%
# This is a region definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Note that all values are separated by *tabs*.

Background: # Relative path of background image file
None

CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)

Obstacles: # Names of regions to treat as obstacles

Regions: # Stored as JSON string
[
    {
        "name": "boundary", 
        "color": [
            204, 
            50, 
            50
        ], 
        "position": [
            85, 
            78
        ], 
        "type": "rect", 
        "size": [
            532, 
            407
        ]
    }, 
    {
        "name": "kitchen", 
        "color": [
            255, 
            0, 
            0
        ], 
        "holeList": [], 
        "points": [
            [
                0, 
                0
            ], 
            [
                1, 
                0
            ], 
            [
                174, 
                0
            ], 
            [
                175, 
                0
            ], 
            [
                175, 
                113
            ], 
            [
                0, 
                113
            ]
        ], 
        "position": [
            113, 
            353
        ], 
        "type": "poly", 
        "size": [
            175, 
            113
        ]
    }, 
    {
        "name": "r2", 
        "color": [
            204, 
            50, 
            50
        ], 
        "position": [
            382, 
            98
        ], 
        "type": "rect", 
        "size": [
            179, 
            97
        ]
    }, 
    {
        "name": "r1", 
        "color": [
            176, 
            0, 
            255
        ], 
        "position": [
            104, 
            99
        ], 
        "type": "rect", 
        "size": [
            171, 
            108
        ]
    }
]

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)

