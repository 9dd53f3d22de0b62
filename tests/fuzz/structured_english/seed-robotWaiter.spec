# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
deliver, 1
pick_up, 1

CompileOptions:
convexify: False
fastslow: False

CurrentConfigName:
BasicSim

Customs: # List of custom propositions
cam_needs_food
jim_needs_food
carrying_food

RegionFile: # Relative path of region description file
fuzz.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
food_ready, 1
cam_order, 1
jim_order, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
r4 = p3
r2 = p5
Jim = p9
Cam = p10
others = p1
Table = p8
kitchen = p7

Spec: # Specification in structured English
robot starts with false
infinitely often food_ready

# How to get food
carrying_food is set on kitchen and pick_up and reset on deliver
if you are not sensing food_ready then do not pick_up

# We can only carry one thing at a time
if you are activating carrying_food then do not pick_up

# We need food to deliver
if you are not activating carrying_food then do not deliver

# Satisfy all orders
cam_needs_food is set on cam_order and reset on Cam and deliver
jim_needs_food is set on jim_order and reset on Jim and deliver
infinitely often not cam_needs_food
infinitely often not jim_needs_food

# Instantaneous reaction stuff
if you were activating start of cam_needs_food then stay there
if you were activating start of jim_needs_food then stay there


%%%% regions %%%%
# This is a region definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Note that all values are separated by *tabs*.

Background: # Relative path of background image file
None

CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)
boundary	0
boundary	11
boundary	20

Obstacles: # Names of regions to treat as obstacles
r5
r3
r1

Regions: # Stored as JSON string
[
    {
        "name": "r5", 
        "color": [
            0, 
            0, 
            255
        ], 
        "height": 0, 
        "position": [
            500.0, 
            214.0
        ], 
        "type": "rect", 
        "size": [
            17.0, 
            202.0
        ]
    }, 
    {
        "name": "r3", 
        "color": [
            255, 
            0, 
            255
        ], 
        "height": 0, 
        "position": [
            384.0, 
            68.0
        ], 
        "type": "rect", 
        "size": [
            19.0, 
            192.0
        ]
    }, 
    {
        "name": "r1", 
        "color": [
            0, 
            255, 
            0
        ], 
        "height": 0, 
        "position": [
            381.0, 
            377.0
        ], 
        "type": "rect", 
        "size": [
            17.0, 
            208.0
        ]
    }, 
    {
        "name": "kitchen", 
        "color": [
            255, 
            255, 
            0
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                14.0, 
                0.0
            ], 
            [
                88.0, 
                0.0
            ], 
            [
                88.0, 
                97.0
            ], 
            [
                14.0, 
                97.0
            ], 
            [
                0.0, 
                97.0
            ]
        ], 
        "position": [
            601.0, 
            456.0
        ], 
        "type": "poly", 
        "size": [
            88.0, 
            97.0
        ]
    }, 
    {
        "name": "r4", 
        "color": [
            0, 
            255, 
            0
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                15.0, 
                0.0
            ], 
            [
                29.0, 
                0.0
            ], 
            [
                103.0, 
                0.0
            ], 
            [
                103.0, 
                32.0
            ], 
            [
                64.0, 
                32.0
            ], 
            [
                18.0, 
                32.0
            ], 
            [
                0.0, 
                32.0
            ]
        ], 
        "position": [
            586.0, 
            553.0
        ], 
        "type": "poly", 
        "size": [
            103.0, 
            32.0
        ]
    }, 
    {
        "name": "r2", 
        "color": [
            255, 
            128, 
            0
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                103.0, 
                0.0
            ], 
            [
                103.0, 
                20.0
            ], 
            [
                29.0, 
                20.0
            ], 
            [
                15.0, 
                20.0
            ], 
            [
                0.0, 
                20.0
            ]
        ], 
        "position": [
            586.0, 
            436.0
        ], 
        "type": "poly", 
        "size": [
            103.0, 
            20.0
        ]
    }, 
    {
        "name": "Cam", 
        "color": [
            0, 
            0, 
            255
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                167.0, 
                2.0
            ], 
            [
                163.0, 
                77.0
            ], 
            [
                7.0, 
                77.0
            ]
        ], 
        "position": [
            123.0, 
            106.0
        ], 
        "type": "poly", 
        "size": [
            167.0, 
            77.0
        ]
    }, 
    {
        "name": "Jim", 
        "color": [
            0, 
            0, 
            255
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                157.0, 
                78.0
            ], 
            [
                0.0, 
                79.0
            ], 
            [
                2.0, 
                0.0
            ], 
            [
                158.0, 
                0.0
            ]
        ], 
        "position": [
            128.0, 
            453.0
        ], 
        "type": "poly", 
        "size": [
            158.0, 
            79.0
        ]
    }, 
    {
        "name": "boundary", 
        "color": [
            192, 
            192, 
            192
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                305.0, 
                0.0
            ], 
            [
                324.0, 
                0.0
            ], 
            [
                498.0, 
                0.0
            ], 
            [
                610.0, 
                0.0
            ], 
            [
                610.0, 
                39.0
            ], 
            [
                610.0, 
                149.0
            ], 
            [
                610.0, 
                174.0
            ], 
            [
                610.0, 
                368.0
            ], 
            [
                610.0, 
                388.0
            ], 
            [
                610.0, 
                485.0
            ], 
            [
                610.0, 
                517.0
            ], 
            [
                571.0, 
                517.0
            ], 
            [
                525.0, 
                517.0
            ], 
            [
                507.0, 
                517.0
            ], 
            [
                506.0, 
                517.0
            ], 
            [
                463.0, 
                517.0
            ], 
            [
                461.0, 
                517.0
            ], 
            [
                319.0, 
                517.0
            ], 
            [
                302.0, 
                517.0
            ], 
            [
                0.0, 
                517.0
            ]
        ], 
        "position": [
            79.0, 
            68.0
        ], 
        "type": "poly", 
        "size": [
            610.0, 
            517.0
        ]
    }, 
    {
        "name": "Table", 
        "color": [
            255, 
            128, 
            0
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                0.0, 
                0.0
            ], 
            [
                156.0, 
                0.0
            ], 
            [
                156.0, 
                270.0
            ], 
            [
                0.0, 
                270.0
            ]
        ], 
        "position": [
            130.0, 
            183.0
        ], 
        "type": "poly", 
        "size": [
            156.0, 
            270.0
        ]
    }
]

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)
r3	boundary	403.0	68.0	384.0	68.0
r1	boundary	381.0	585.0	398.0	585.0
kitchen	r4	689.0	553.0	615.0	553.0	601.0	553.0	615.0	553.0
kitchen	r2	601.0	456.0	615.0	456.0	689.0	456.0	615.0	456.0
kitchen	boundary	689.0	456.0	689.0	553.0
r4	boundary	689.0	585.0	650.0	585.0	604.0	585.0	650.0	585.0	604.0	585.0	586.0	585.0	689.0	553.0	689.0	585.0
r2	boundary	689.0	456.0	689.0	436.0
Cam	Table	130.0	183.0	286.0	183.0
Jim	Table	130.0	453.0	286.0	453.0

