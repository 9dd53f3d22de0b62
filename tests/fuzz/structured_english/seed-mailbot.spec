# This is a specification definition file for the LTLMoP toolkit.
# Format details are described at the beginning of each section below.


======== SETTINGS ========

Actions: # List of action propositions and their state (enabled = 1, disabled = 0)
resynthesize, 1

CompileOptions:
convexify: True
parser: nltk
symbolic: False
use_region_bit_encoding: True
synthesizer: jtlv
fastslow: True
decompose: True

CurrentConfigName:
mailbotSim

Customs: # List of custom propositions
_add_to_letters

OpenWorld: # List of OpenWorld propositions/correspondences
letters
letters->Offices

RegionFile: # Relative path of region description file
fuzz.regions

Sensors: # List of sensor propositions and their state (enabled = 1, disabled = 0)
newLetterRecipient, 1


======== SPECIFICATION ========

RegionMapping: # Mapping between region names and their decomposed counterparts
hallN = p15, p16
r5 = p2
r6 = p1
r1 = p6
closet = p12
r3 = p4
mailRoom = p7
hallC = p11
lounge = p8
r2 = p5
others = 
hallW = p13, p14
r4 = p3

Spec: # Specification in structured English
### Group & Correspondence definitions ###

# Letter recipients that the robot already knows about.
Group Letters is empty

# Regions that each letter needs to be delivered to.
Group Offices is empty

# Regions to patrol if the robot is not carrying letters.
Group PatrolRooms is mailRoom, hallW, hallN

Letters correspond to Offices

### Mission tasks ###

# Deliver letters to their recipients' offices:
If you are sensing any Letter then go to the corresponding Office

# If you are not carrying any letters, patrol the building:
If you are not sensing any Letters then visit each PatrolRoom

### Open-world settings ###
If you are sensing newLetterRecipient then add to group Letters and resynthesize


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
        "name": "r1", 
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
                3.0
            ], 
            [
                90.0, 
                0.0
            ], 
            [
                92.0, 
                106.0
            ], 
            [
                0.0, 
                106.0
            ]
        ], 
        "position": [
            448.0, 
            271.0
        ], 
        "type": "poly", 
        "size": [
            92.0, 
            106.0
        ]
    }, 
    {
        "name": "hallC", 
        "color": [
            160, 
            32, 
            240
        ], 
        "holeList": [], 
        "height": 0.0, 
        "points": [
            [
                0.0, 
                111.0
            ], 
            [
                110.0, 
                1.0
            ], 
            [
                211.0, 
                0.0
            ], 
            [
                215.0, 
                56.0
            ], 
            [
                75.0, 
                189.0
            ], 
            [
                14.0, 
                193.0
            ]
        ], 
        "position": [
            430.0, 
            376.0
        ], 
        "type": "poly", 
        "size": [
            215.0, 
            193.0
        ]
    }, 
    {
        "name": "hallW", 
        "color": [
            255, 
            165, 
            0
        ], 
        "holeList": [], 
        "height": 0.0, 
        "points": [
            [
                0.0, 
                1.0
            ], 
            [
                119.0, 
                1.0
            ], 
            [
                154.0, 
                0.0
            ], 
            [
                268.0, 
                0.0
            ], 
            [
                282.0, 
                82.0
            ], 
            [
                80.0, 
                82.0
            ], 
            [
                64.0, 
                79.0
            ], 
            [
                6.0, 
                79.0
            ]
        ], 
        "position": [
            162.0, 
            487.0
        ], 
        "type": "poly", 
        "size": [
            282.0, 
            82.0
        ]
    }, 
    {
        "name": "hallN", 
        "color": [
            255, 
            255, 
            0
        ], 
        "holeList": [], 
        "height": 0.0, 
        "points": [
            [
                0.0, 
                3.0
            ], 
            [
                102.0, 
                0.0
            ], 
            [
                102.0, 
                99.0
            ], 
            [
                103.0, 
                121.0
            ], 
            [
                103.0, 
                228.0
            ], 
            [
                2.0, 
                229.0
            ], 
            [
                0.0, 
                123.0
            ], 
            [
                0.0, 
                105.0
            ]
        ], 
        "position": [
            538.0, 
            148.0
        ], 
        "type": "poly", 
        "size": [
            103.0, 
            229.0
        ]
    }, 
    {
        "name": "boundary", 
        "color": [
            0, 
            255, 
            0
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                285.0, 
                3.0
            ], 
            [
                376.0, 
                3.0
            ], 
            [
                478.0, 
                0.0
            ], 
            [
                572.0, 
                0.0
            ], 
            [
                572.0, 
                99.0
            ], 
            [
                478.0, 
                99.0
            ], 
            [
                479.0, 
                121.0
            ], 
            [
                571.0, 
                121.0
            ], 
            [
                571.0, 
                228.0
            ], 
            [
                479.0, 
                228.0
            ], 
            [
                483.0, 
                284.0
            ], 
            [
                569.0, 
                281.0
            ], 
            [
                569.0, 
                502.0
            ], 
            [
                338.0, 
                499.0
            ], 
            [
                343.0, 
                417.0
            ], 
            [
                282.0, 
                421.0
            ], 
            [
                282.0, 
                504.0
            ], 
            [
                80.0, 
                504.0
            ], 
            [
                80.0, 
                421.0
            ], 
            [
                64.0, 
                418.0
            ], 
            [
                64.0, 
                505.0
            ], 
            [
                6.0, 
                505.0
            ], 
            [
                6.0, 
                418.0
            ], 
            [
                0.0, 
                340.0
            ], 
            [
                0.0, 
                254.0
            ], 
            [
                119.0, 
                254.0
            ], 
            [
                119.0, 
                340.0
            ], 
            [
                154.0, 
                339.0
            ], 
            [
                154.0, 
                255.0
            ], 
            [
                268.0, 
                255.0
            ], 
            [
                268.0, 
                339.0
            ], 
            [
                378.0, 
                229.0
            ], 
            [
                286.0, 
                229.0
            ], 
            [
                286.0, 
                126.0
            ], 
            [
                376.0, 
                123.0
            ], 
            [
                376.0, 
                105.0
            ], 
            [
                285.0, 
                105.0
            ]
        ], 
        "position": [
            162.0, 
            148.0
        ], 
        "type": "poly", 
        "size": [
            572.0, 
            505.0
        ]
    }, 
    {
        "name": "closet", 
        "color": [
            255, 
            255, 
            0
        ], 
        "height": 0, 
        "position": [
            168.0, 
            566.0
        ], 
        "type": "rect", 
        "size": [
            58.0, 
            87.0
        ]
    }, 
    {
        "name": "mailRoom", 
        "color": [
            0, 
            255, 
            0
        ], 
        "height": 0.0, 
        "position": [
            242.0, 
            569.0
        ], 
        "type": "rect", 
        "size": [
            202.0, 
            83.0
        ]
    }, 
    {
        "name": "r5", 
        "color": [
            255, 
            165, 
            0
        ], 
        "height": 0, 
        "position": [
            316.0, 
            403.0
        ], 
        "type": "rect", 
        "size": [
            114.0, 
            84.0
        ]
    }, 
    {
        "name": "r6", 
        "color": [
            255, 
            0, 
            0
        ], 
        "height": 0, 
        "position": [
            162.0, 
            402.0
        ], 
        "type": "rect", 
        "size": [
            119.0, 
            86.0
        ]
    }, 
    {
        "name": "r4", 
        "color": [
            255, 
            0, 
            0
        ], 
        "height": 0, 
        "position": [
            447.0, 
            151.0
        ], 
        "type": "rect", 
        "size": [
            91.0, 
            102.0
        ]
    }, 
    {
        "name": "r3", 
        "color": [
            0, 
            255, 
            0
        ], 
        "height": 0, 
        "position": [
            640.0, 
            148.0
        ], 
        "type": "rect", 
        "size": [
            94.0, 
            99.0
        ]
    }, 
    {
        "name": "r2", 
        "color": [
            0, 
            255, 
            0
        ], 
        "height": 0, 
        "position": [
            641.0, 
            269.0
        ], 
        "type": "rect", 
        "size": [
            92.0, 
            107.0
        ]
    }, 
    {
        "name": "lounge", 
        "color": [
            0, 
            0, 
            255
        ], 
        "holeList": [], 
        "height": 0, 
        "points": [
            [
                5.0, 
                136.0
            ], 
            [
                145.0, 
                3.0
            ], 
            [
                231.0, 
                0.0
            ], 
            [
                231.0, 
                221.0
            ], 
            [
                0.0, 
                218.0
            ]
        ], 
        "position": [
            500.0, 
            429.0
        ], 
        "type": "poly", 
        "size": [
            231.0, 
            221.0
        ]
    }
]

Transitions: # Region 1 Name, Region 2 Name, Bidirectional transition faces (face1_x1, face1_y1, face1_x2, face1_y2, face2_x1, ...)
r1	hallN	538.0	271.0	540.0	377.0
r1	boundary	448.0	377.0	540.0	377.0	448.0	377.0	448.0	274.0	538.0	271.0	448.0	274.0
hallC	hallW	430.0	487.0	444.0	569.0
hallC	hallN	641.0	376.0	540.0	377.0
hallC	boundary	540.0	377.0	430.0	487.0	641.0	376.0	645.0	432.0	505.0	565.0	444.0	569.0
hallC	lounge	505.0	565.0	645.0	432.0
hallW	boundary	168.0	566.0	162.0	488.0	281.0	488.0	316.0	487.0	226.0	566.0	242.0	569.0
hallW	closet	168.0	566.0	226.0	566.0
hallW	mailRoom	444.0	569.0	242.0	569.0
hallW	r5	316.0	487.0	430.0	487.0
hallW	r6	162.0	488.0	281.0	488.0
hallN	boundary	538.0	271.0	538.0	253.0	641.0	269.0	640.0	247.0	538.0	151.0	640.0	148.0
hallN	r4	538.0	151.0	538.0	253.0
hallN	r3	640.0	247.0	640.0	148.0
hallN	r2	641.0	269.0	641.0	376.0
boundary	closet	168.0	566.0	168.0	653.0	226.0	653.0	168.0	653.0	226.0	653.0	226.0	566.0
boundary	mailRoom	242.0	652.0	242.0	569.0	444.0	652.0	444.0	569.0	444.0	652.0	242.0	652.0
boundary	r5	430.0	403.0	430.0	487.0	430.0	403.0	316.0	403.0	316.0	487.0	316.0	403.0
boundary	r6	281.0	402.0	162.0	402.0	162.0	488.0	162.0	402.0	281.0	402.0	281.0	488.0
boundary	r4	538.0	151.0	447.0	151.0	447.0	253.0	447.0	151.0	538.0	253.0	447.0	253.0
boundary	r3	734.0	247.0	640.0	247.0	734.0	148.0	734.0	247.0	734.0	148.0	640.0	148.0
boundary	r2	641.0	269.0	733.0	269.0	641.0	376.0	733.0	376.0	733.0	269.0	733.0	376.0
boundary	lounge	731.0	650.0	731.0	429.0	645.0	432.0	731.0	429.0	731.0	650.0	500.0	647.0	505.0	565.0	500.0	647.0

