# structface canonical landmarks: the anatomical points every face exposes.
#
# Positions are the default head's, in millimetres, in the head frame:
#   origin midway between the pupils on the corneal plane,
#   +x toward the subject's LEFT (the viewer's right), +y up, +z out of the face toward a frontal viewer.
# Each landmark rides on one minimal region of the region database (regions.yaml) and moves with it.
#
# `bilateral` entries are written for the subject's LEFT side (+x) and instanced as `left-NAME` and
# `right-NAME` (x mirrored); `midline` entries keep their name. Region names are written without the
# side prefix; the landmark's own side is used.
#
# `faces` (up or down, optional) marks the landmarks that the closed lips put at one point, the
# upper lip's underside facing down and the lower lip's top up: on a scan or a user's mesh each
# takes the nearest skin vertex whose normal points its way. Without it, the upper and lower
# lips' lateral landmarks fell on one vertex of the scan head, one lip's inner regions grew over
# the other's inner face, and an open mouth hung that face down with the jaw in torn curtains.
#
# Proportions (approximate adult averages; Farkas, "Anthropometry of the Head and Face", 1994;
# DESIGN.md): interpupillary 63 mm, eye fissure about 30 mm, intercanthal about 33 mm, nose width at
# the alae 34 mm, mouth width 50 mm, nasion to menton 121 mm, head breadth 150 mm. The lid opening's
# inner corner sits 1.5 mm lateral of the canthal angle, at the caruncle (fissure 28.5 mm and
# intercanthal 35 mm as the eye-corner landmarks measure them, both within the adult range).
format: structface-landmarks/1
units: mm

bilateral:
  pupil:               {at: [  31.5,    0.0,    0.7], region: eyeball}
  eyeball-centre:      {at: [  31.5,    0.0,  -12.0], region: eyeball}
  eye-inner-corner:    {at: [  17.5,   -1.0,    4.1], region: eye-inner-canthus}
  eye-outer-corner:    {at: [  46.0,    1.5,   -8.8], region: eye-outer-canthus}
  upper-lid-inner:     {at: [  24.4,    4.3,   -1.9], region: upper-lid}
  upper-lid-mid:       {at: [  31.5,    5.6,   -0.2], region: upper-lid}
  upper-lid-outer:     {at: [  37.9,    4.9,   -1.7], region: upper-lid}
  lower-lid-inner:     {at: [  24.4,   -3.4,   -1.5], region: lower-lid}
  lower-lid-mid:       {at: [  31.5,   -4.0,    0.5], region: lower-lid}
  lower-lid-outer:     {at: [  37.9,   -2.7,   -0.9], region: lower-lid}
  eye-cover-fold-inner: {at: [  24.0,   12.0,    6.8], region: eye-cover-fold-medial}
  eye-cover-fold-outer: {at: [  40.0,   12.0,   -5.2], region: eye-cover-fold-lateral}
  glabella-line-top:   {at: [   7.0,   24.0,   12.4], region: glabellar-furrow}
  glabella-line-bottom: {at: [   6.0,   13.0,   12.2], region: glabellar-furrow}
  upper-lid-crease-inner: {at: [  22.0,    9.5,   -6.5], region: upper-lid-crease}
  upper-lid-crease-mid: {at: [  31.5,   10.5,   -3.8], region: upper-lid-crease}
  upper-lid-crease-outer: {at: [  42.0,    8.5,   -7.2], region: upper-lid-crease}
  lower-lid-furrow-inner: {at: [  23.0,   -8.0,   -4.7], region: lower-lid-furrow}
  lower-lid-furrow-mid: {at: [  31.5,   -9.5,   -2.3], region: lower-lid-furrow}
  lower-lid-furrow-outer: {at: [  41.0,   -7.5,   -5.0], region: lower-lid-furrow}
  mentolabial-side:    {at: [  13.0,  -86.0,    2.2], region: mentolabial-furrow}
  brow-head:           {at: [  17.0,   20.0,   11.5], region: brow-medial}
  brow-inner-mid:      {at: [  26.0,   24.0,    8.0], region: brow-medial}
  brow-peak:           {at: [  36.0,   26.5,    3.0], region: brow-central}
  brow-outer-mid:      {at: [  46.0,   24.5,   -2.8], region: brow-lateral}
  brow-tail:           {at: [  55.0,   19.0,   -8.7], region: brow-lateral}
  above-brow-inner:    {at: [  18.0,   31.0,    9.7], region: above-brow-medial}
  above-brow-mid:      {at: [  34.0,   35.0,    2.9], region: above-brow-central}
  above-brow-outer:    {at: [  50.0,   32.0,   -8.0], region: above-brow-lateral}
  forehead-inner:      {at: [  21.0,   50.0,    4.6], region: forehead-medial}
  forehead-outer:      {at: [  46.0,   46.0,   -7.8], region: forehead-lateral}
  temple:              {at: [  66.0,   17.7,  -32.6], region: temple}
  nose-side:           {at: [  11.0,  -14.0,   10.0], region: nose-bridge-side}
  alare:               {at: [  17.0,  -40.0,   11.5], region: nose-wing}
  nostril-outer:       {at: [  13.0,  -42.0,   14.2], region: nose-wing}
  nostril-inner:       {at: [   6.0,  -44.0,    8.3], region: nose-wing}
  infraorbital:        {at: [  28.0,  -17.0,    5.9], region: infraorbital}
  cheekbone:           {at: [  44.0,  -20.0,    3.1], region: malar}
  zygion:              {at: [  63.9,  -10.4,  -27.5], region: lateral-cheek}
  nasolabial-top:      {at: [  20.0,  -42.0,    7.2], region: nasolabial-furrow-upper}
  nasolabial-mid:      {at: [  26.0,  -54.0,    6.1], region: nasolabial-furrow-middle}
  nasolabial-end:      {at: [  31.0,  -67.0,    0.5], region: nasolabial-furrow-lower}
  philtrum-side:       {at: [   8.0,  -52.0,   10.7], region: upper-lip-medial}
  upper-lip-skin-outer: {at: [  17.0,  -53.0,    8.9], region: upper-lip-lateral}
  upper-lip-peak:      {at: [   6.0,  -57.0,   12.5], region: upper-lip-red-medial-outer}
  upper-lip-lateral:   {at: [  15.0,  -60.0,   11.7], region: upper-lip-red-lateral-outer}
  mouth-corner:        {at: [  25.0,  -66.8,    4.0], region: lip-corner}
  inner-mouth-corner:  {at: [  22.0,  -66.6,    5.8], region: lip-corner}
  inner-upper-lip:     {at: [   9.0,  -66.1,   10.9], region: upper-lip-red-medial-inner, faces: down}
  inner-lower-lip:     {at: [   9.0,  -66.1,   10.9], region: lower-lip-red-medial-inner, faces: up}
  inner-upper-lip-lateral: {at: [  18.0,  -66.4,    7.9], region: upper-lip-red-lateral-inner, faces: down}
  inner-lower-lip-lateral: {at: [  18.0,  -66.4,    7.9], region: lower-lip-red-lateral-inner, faces: up}
  # the middle of each lip's red front, between its border and the meeting line: the outer
  # bands of the red grow from here and from the border
  upper-lip-front:     {at: [   7.5,  -61.8,   13.6], region: upper-lip-red-medial-outer}
  upper-lip-front-lateral: {at: [  16.5,  -63.2,   10.6], region: upper-lip-red-lateral-outer}
  lower-lip-front:     {at: [   7.5,  -70.5,   11.8], region: lower-lip-red-medial-outer}
  lower-lip-front-lateral: {at: [  16.5,  -69.2,    8.5], region: lower-lip-red-lateral-outer}
  lower-lip-lateral:   {at: [  15.0,  -72.0,    9.4], region: lower-lip-red-lateral-outer}
  lower-lip-medial:    {at: [   6.0,  -75.0,   10.4], region: lower-lip-red-medial-outer}
  lower-lip-skin-outer: {at: [  14.0,  -82.0,    1.5], region: lower-lip-skin-lateral}
  buccal:              {at: [  36.0,  -67.0,   -2.3], region: buccal}
  below-corner:        {at: [  26.0,  -82.0,   -6.8], region: below-corner}
  masseter:            {at: [  57.2,  -54.9,  -38.1], region: masseter}
  gonion:              {at: [  59.0,  -79.0,  -51.6], region: masseter}
  tragion:             {at: [  75.4,  -12.0,  -82.5], region: ear}
  ear-top:             {at: [  78.6,   16.4,  -87.1], region: ear}
  ear-lobe:            {at: [  72.0,  -40.4,  -84.0], region: ear}
  eurion:              {at: [  73.2,   34.7,  -91.9], region: scalp}
  neck-side:           {at: [  41.6, -128.0,  -45.3], region: neck-side}
  contour-1:           {at: [  68.0,   -1.6,  -48.7], region: lateral-cheek}
  contour-2:           {at: [  65.1,  -19.3,  -47.1], region: lateral-cheek}
  contour-3:           {at: [  61.6,  -36.0,  -43.1], region: masseter}
  contour-4:           {at: [  57.7,  -52.0,  -36.6], region: masseter}
  contour-5:           {at: [  52.7,  -66.5,  -28.1], region: masseter}
  contour-6:           {at: [  47.0,  -82.0,  -26.2], region: below-corner}
  contour-7:           {at: [  35.0,  -95.0,  -15.7], region: below-corner}
  contour-8:           {at: [  19.0, -106.0,   -0.5], region: chin-boss}
  # the scalp about as far behind the hairline as the forehead's sites are below it, so that
  # the forehead (which wrinkles) ends at the hairline and the scalp (which does not) begins
  scalp-front-side:    {at: [  36.9,   80.8,  -30.1], region: scalp}

midline:
  trichion:            {at: [   0.0,   72.0,   -3.7], region: forehead-central}
  forehead-mid:        {at: [   0.0,   48.0,    8.5], region: forehead-central}
  glabella:            {at: [   0.0,   19.0,   12.4], region: between-brow}
  nasion:              {at: [   0.0,   10.0,   12.3], region: nose-root}
  nose-bridge-upper:   {at: [   0.0,   -4.0,   16.3], region: nose-bridge}
  nose-bridge-lower:   {at: [   0.0,  -18.0,   23.6], region: nose-bridge}
  nose-tip:            {at: [   0.0,  -34.0,   29.9], region: nose-tip}
  subnasale:           {at: [   0.0,  -46.0,   15.8], region: nose-tip}
  philtrum:            {at: [   0.0,  -51.0,   11.5], region: upper-lip-central}
  upper-lip-top:       {at: [   0.0,  -58.0,   13.3], region: upper-lip-red-central-outer}
  inner-upper-lip-mid: {at: [   0.0,  -66.0,   11.8], region: upper-lip-red-central-inner, faces: down}
  stomion:             {at: [   0.0,  -66.0,   11.8], region: upper-lip-red-central-inner}
  inner-lower-lip-mid: {at: [   0.0,  -66.0,   11.8], region: lower-lip-red-central-inner, faces: up}
  upper-lip-front-mid: {at: [   0.0,  -62.2,   14.0], region: upper-lip-red-central-outer}
  lower-lip-front-mid: {at: [   0.0,  -71.0,   12.6], region: lower-lip-red-central-outer}
  lower-lip-bottom:    {at: [   0.0,  -76.0,    9.8], region: lower-lip-red-central-outer}
  lower-lip-skin:      {at: [   0.0,  -81.0,    5.0], region: lower-lip-skin-central}
  sublabiale:          {at: [   0.0,  -86.0,    5.5], region: mentolabial-furrow}
  pogonion:            {at: [   0.0, -100.0,    9.7], region: chin-boss}
  menton:              {at: [   0.0, -112.0,   -2.3], region: chin-boss}
  tongue-tip:          {at: [   0.0,  -67.0,   -3.0], region: tongue}
  jaw-joint:           {at: [   0.0,  -14.0,  -72.0], region: jaw}
  # where the head turns (AU51-58): in the neck, behind its axis (the cervical spine) and
  # 16 mm below its top. The neck bends between its base and top as a beam does, whose ends
  # turn about its middle; about a pivot level with the ears the neck's top swung 35 mm back
  # as the head nodded down and the neck's front folded over.
  head-pivot:          {at: [   0.0, -120.0,  -80.0], region: skull}
  vertex:              {at: [   0.0,  105.7,  -77.7], region: scalp}
  scalp-front:         {at: [   0.0,   91.1,  -26.4], region: scalp}
  opisthocranion:      {at: [   0.0,   39.1, -178.8], region: scalp}
  neck-front:          {at: [   0.0, -135.0,  -24.0], region: neck-front}

# The 68-point iBUG / 300-W scheme (as used by dlib and OpenFace), 0-based order. Image-left points
# (indices 0-7, 17-21, 31-32, 36-41, 48-50, 58-61, 67) are on the subject's right.
ibug68: [
  right-contour-1, right-contour-2, right-contour-3, right-contour-4, right-contour-5,
  right-contour-6, right-contour-7, right-contour-8, menton,
  left-contour-8, left-contour-7, left-contour-6, left-contour-5, left-contour-4,
  left-contour-3, left-contour-2, left-contour-1,
  right-brow-tail, right-brow-outer-mid, right-brow-peak, right-brow-inner-mid, right-brow-head,
  left-brow-head, left-brow-inner-mid, left-brow-peak, left-brow-outer-mid, left-brow-tail,
  nasion, nose-bridge-upper, nose-bridge-lower, nose-tip,
  right-nostril-outer, right-nostril-inner, subnasale, left-nostril-inner, left-nostril-outer,
  right-eye-outer-corner, right-upper-lid-outer, right-upper-lid-inner, right-eye-inner-corner,
  right-lower-lid-inner, right-lower-lid-outer,
  left-eye-inner-corner, left-upper-lid-inner, left-upper-lid-outer, left-eye-outer-corner,
  left-lower-lid-outer, left-lower-lid-inner,
  right-mouth-corner, right-upper-lip-lateral, right-upper-lip-peak, upper-lip-top,
  left-upper-lip-peak, left-upper-lip-lateral, left-mouth-corner,
  left-lower-lip-lateral, left-lower-lip-medial, lower-lip-bottom, right-lower-lip-medial,
  right-lower-lip-lateral,
  right-inner-mouth-corner, right-inner-upper-lip, inner-upper-lip-mid, left-inner-upper-lip,
  left-inner-mouth-corner, left-inner-lower-lip, inner-lower-lip-mid, right-inner-lower-lip,
]
