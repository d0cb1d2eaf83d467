# AI2-THOR / ProcTHOR object type -> how it appears in an imported world
# (src/active_object_search/sim/importer/labels.py, furnish.py).
#   coco:  COCO class (data/coco_classes.txt) when the thing is one; omitted: no COCO class
#          (it is still placed: furniture the robot must drive around, receptacles)
#   kind:  furniture kind of docs/world_format.md, or `object` (a small labelled box)
#   size:  furniture [length along the wall, depth from the wall, height] in m; these are
#          common catalogue sizes of the piece (the priors give no sizes). Objects take
#          the simulator's default size per class (world.DEFAULT_OBJECT_SIZES).
# Types missing here (Pen, Statue, KeyChain, Candle, Plate, ...) have no COCO class and no
# role in the search; the furnisher skips them.
types:
  # ---- furniture on the floor (ProcTHOR onFloor, not pickupable)
  Bed:          {coco: bed, kind: box, size: [1.4, 2.0, 0.55], color: [235, 225, 200]}
  Sofa:         {coco: couch, kind: box, size: [1.9, 0.9, 0.85], color: [70, 95, 150]}
  ArmChair:     {coco: chair, kind: box, size: [0.8, 0.8, 0.85], color: [90, 115, 160]}
  Chair:        {coco: chair, kind: chair, size: [0.45, 0.45, 0.9]}
  DiningTable:  {coco: dining table, kind: table, size: [1.2, 0.8, 0.75]}
  CoffeeTable:  {kind: table, size: [1.0, 0.55, 0.45]}
  SideTable:    {kind: box, size: [0.45, 0.4, 0.55], color: [150, 110, 75]}
  Desk:         {kind: table, size: [1.1, 0.6, 0.75]}
  Dresser:      {kind: box, size: [1.0, 0.5, 0.85], color: [160, 120, 85]}
  TVStand:      {kind: box, size: [1.2, 0.45, 0.5], color: [90, 70, 55]}
  ShelvingUnit: {kind: shelf, size: [0.8, 0.35, 1.6]}
  Fridge:       {coco: refrigerator, kind: box, size: [0.65, 0.65, 1.8], color: [225, 228, 232]}
  CounterTop:   {kind: box, size: [1.6, 0.6, 0.9], color: [205, 200, 190]}
  GarbageCan:   {kind: box, size: [0.3, 0.3, 0.4], color: [80, 80, 80]}
  Ottoman:      {kind: box, size: [0.5, 0.5, 0.4], color: [120, 90, 70]}
  Stool:        {kind: box, size: [0.35, 0.35, 0.65], color: [140, 100, 60]}
  # R2V fixtures only (never sampled from the priors: the plan says where they are);
  # sizes are the plan's, the height is this one
  Toilet:       {coco: toilet, kind: box, size: [0.4, 0.7, 0.75], color: [245, 245, 245]}
  Sink:         {coco: sink, kind: box, size: [0.6, 0.45, 0.85], color: [235, 235, 240]}
  Bathtub:      {kind: box, size: [1.6, 0.75, 0.55], color: [240, 240, 245]}
  # ---- small objects (ProcTHOR receptacle contents)
  # the TV stands on the TV stand (ProcTHOR annotates Television in no room; AI2-THOR
  # living rooms have one): placed by the furnisher's `companions` rule below
  Television:   {coco: tv}
  RemoteControl: {coco: remote}
  Laptop:       {coco: laptop}
  CellPhone:    {coco: cell phone}
  Book:         {coco: book}
  AlarmClock:   {coco: clock}
  Vase:         {coco: vase}
  HousePlant:   {coco: potted plant}
  TeddyBear:    {coco: teddy bear}
  BaseballBat:  {coco: baseball bat}
  BasketBall:   {coco: sports ball}
  TennisRacket: {coco: tennis racket}
  Cup:          {coco: cup}
  # a mug is a cup to a COCO detector
  Mug:          {coco: cup}
  Bowl:         {coco: bowl}
  Spoon:        {coco: spoon}
  Fork:         {coco: fork}
  Knife:        {coco: knife}
  # COCO has one knife class
  ButterKnife:  {coco: knife}
  Bottle:       {coco: bottle}
  WineBottle:   {coco: bottle}
  # soap and spray bottles look like bottles to a COCO detector
  SoapBottle:   {coco: bottle}
  SprayBottle:  {coco: bottle}
  Apple:        {coco: apple}
  Microwave:    {coco: microwave}
  Toaster:      {coco: toaster}
# R2V fixture category -> the type it becomes (placed where the plan draws it)
fixtures:
  cooking_counter: CounterTop
  toilet: Toilet
  washing_basin: Sink
  bathtub: Bathtub
# objects that always come with a piece of furniture: [type, probability]
companions:
  TVStand: [Television, 0.9]
