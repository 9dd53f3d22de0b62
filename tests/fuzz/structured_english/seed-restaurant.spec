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
fuzz.regions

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

%%%% regions %%%%
# This is a region definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.
# Note that all values are separated by *tabs*.
# gr1x example: a restaurant (paper Example 3).

Background: # Relative path of background image file
None

CalibrationPoints: # Vertices to use for map calibration: (vertex_region_name, vertex_index)

Obstacles: # Names of regions to treat as obstacles
bar

Regions: # Stored as JSON string
[
    {
        "name": "boundary",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            0,
            0
        ],
        "type": "rect",
        "size": [
            500,
            300
        ],
        "holeList": []
    },
    {
        "name": "kitchen",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            0,
            0
        ],
        "type": "rect",
        "size": [
            100,
            300
        ],
        "holeList": []
    },
    {
        "name": "aisle",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            100,
            0
        ],
        "type": "rect",
        "size": [
            100,
            300
        ],
        "holeList": []
    },
    {
        "name": "table1",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            200,
            0
        ],
        "type": "rect",
        "size": [
            150,
            100
        ],
        "holeList": []
    },
    {
        "name": "table2",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            200,
            100
        ],
        "type": "rect",
        "size": [
            150,
            100
        ],
        "holeList": []
    },
    {
        "name": "table3",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            200,
            200
        ],
        "type": "rect",
        "size": [
            150,
            100
        ],
        "holeList": []
    },
    {
        "name": "bar",
        "color": [
            0,
            128,
            255
        ],
        "position": [
            400,
            0
        ],
        "type": "rect",
        "size": [
            100,
            300
        ],
        "holeList": []
    }
]

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)
kitchen	aisle	100	0	100	300
aisle	table1	200	0	200	100
aisle	table2	200	100	200	200
aisle	table3	200	200	200	300
kitchen	boundary	0	0	0	300
