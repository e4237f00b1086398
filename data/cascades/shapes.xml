<?xml version="1.0"?>
<opencv_storage>
<cascade>
  <stageType>BOOST</stageType>
  <featureType>HAAR</featureType>
  <height>24</height>
  <width>32</width>
  <stageParams>
    <boostType>GAB</boostType>
    <minHitRate>9.9500000000000000e-01</minHitRate>
    <maxFalseAlarm>5.0000000000000000e-01</maxFalseAlarm>
    <weightTrimRate>9.4999999999999996e-01</weightTrimRate>
    <maxDepth>1</maxDepth>
    <maxWeakCount>100</maxWeakCount></stageParams>
  <featureParams>
    <maxCatCount>0</maxCatCount>
    <featSize>1</featSize>
    <mode>BASIC</mode></featureParams>
  <stageNum>14</stageNum>
  <stages>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-7.5497150421142578e-02</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 28 3.0916079878807068e-02</internalNodes>
          <leafValues>
            -9.6101951599121094e-01 9.2496395111083984e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 27 -3.7635996937751770e-02</internalNodes>
          <leafValues>
            8.8552236557006836e-01 -9.8414474725723267e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-1.1153354644775391e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 50 3.1705468893051147e-02</internalNodes>
          <leafValues>
            -8.9152026176452637e-01 8.2707297801971436e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 3 -3.8503617048263550e-02</internalNodes>
          <leafValues>
            8.3474898338317871e-01 -7.8667742013931274e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 38 -7.8368335962295532e-03</internalNodes>
          <leafValues>
            5.6286221742630005e-01 -9.5629501342773438e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-1.1491854190826416e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 15 -6.5418422222137451e-02</internalNodes>
          <leafValues>
            7.7976602315902710e-01 -8.9423835277557373e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 2 -3.6865383386611938e-02</internalNodes>
          <leafValues>
            7.0275586843490601e-01 -8.7695485353469849e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 47 5.9527069330215454e-02</internalNodes>
          <leafValues>
            -7.9162949323654175e-01 6.2200772762298584e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-1.0841073989868164e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 1 -2.3046702146530151e-01</internalNodes>
          <leafValues>
            8.4854012727737427e-01 -5.7266008853912354e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 39 -2.4131506681442261e-02</internalNodes>
          <leafValues>
            7.3907679319381714e-01 -6.0085600614547729e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 35 -1.2874908745288849e-02</internalNodes>
          <leafValues>
            4.8717769980430603e-01 -8.7032389640808105e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 30 3.1077593564987183e-02</internalNodes>
          <leafValues>
            -8.0451118946075439e-01 6.3755577802658081e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 7 -6.9972574710845947e-03</internalNodes>
          <leafValues>
            4.0674212574958801e-01 -7.9981595277786255e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>4</maxWeakCount>
      <stageThreshold>-1.0298655033111572e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 19 -6.5062999725341797e-02</internalNodes>
          <leafValues>
            5.0461894273757935e-01 -8.9002037048339844e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 34 -2.3120015859603882e-02</internalNodes>
          <leafValues>
            3.5483828186988831e-01 -9.8179727792739868e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 51 -5.3330883383750916e-03</internalNodes>
          <leafValues>
            4.9315384030342102e-01 -8.5251456499099731e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 48 4.4137179851531982e-02</internalNodes>
          <leafValues>
            -7.6060110330581665e-01 3.5783115029335022e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-7.0271050930023193e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 6 -3.4429252147674561e-02</internalNodes>
          <leafValues>
            6.4655172824859619e-01 -6.8285280466079712e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 33 -2.2482171654701233e-02</internalNodes>
          <leafValues>
            3.3868095278739929e-01 -9.3666934967041016e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 24 -5.0029382109642029e-02</internalNodes>
          <leafValues>
            4.0522190928459167e-01 -8.2952624559402466e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 18 -6.4566731452941895e-02</internalNodes>
          <leafValues>
            8.6266958713531494e-01 -3.8143527507781982e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 43 -4.7480449080467224e-02</internalNodes>
          <leafValues>
            8.5242289304733276e-01 -3.7274602055549622e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>4</maxWeakCount>
      <stageThreshold>-7.5109493732452393e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 54 8.2778781652450562e-03</internalNodes>
          <leafValues>
            -8.9557319879531860e-01 4.3375480175018311e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 40 2.5566145777702332e-03</internalNodes>
          <leafValues>
            -9.7291707992553711e-01 3.3296978473663330e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 26 -1.4206066727638245e-02</internalNodes>
          <leafValues>
            4.5129311084747314e-01 -6.2175810337066650e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 16 -3.9827197790145874e-02</internalNodes>
          <leafValues>
            4.3326660990715027e-01 -8.5687625408172607e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-1.0180993080139160e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 29 -1.6260460019111633e-02</internalNodes>
          <leafValues>
            7.2653722763061523e-01 -6.1591219902038574e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 49 -4.4402480125427246e-03</internalNodes>
          <leafValues>
            6.3215988874435425e-01 -3.8022583723068237e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 56 2.5808505713939667e-02</internalNodes>
          <leafValues>
            -5.2315849065780640e-01 4.5452246069908142e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 37 -1.2260004878044128e-03</internalNodes>
          <leafValues>
            2.8188952803611755e-01 -9.8000997304916382e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 8 4.6663209795951843e-03</internalNodes>
          <leafValues>
            -7.5837332010269165e-01 3.3447313308715820e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-6.4372199773788452e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 20 -3.2059431076049805e-02</internalNodes>
          <leafValues>
            4.3021252751350403e-01 -7.8759199380874634e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 14 -1.1768198013305664e-01</internalNodes>
          <leafValues>
            7.1563971042633057e-01 -4.3952453136444092e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 0 -5.0941079854965210e-02</internalNodes>
          <leafValues>
            8.6675262451171875e-01 -3.3343550562858582e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 46 -1.4793783426284790e-02</internalNodes>
          <leafValues>
            3.2251730561256409e-01 -8.8172757625579834e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 22 1.5714913606643677e-03</internalNodes>
          <leafValues>
            -4.6629041433334351e-01 5.9431272745132446e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-1.2242205142974854e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 42 -6.5104663372039795e-03</internalNodes>
          <leafValues>
            6.1468309164047241e-01 -5.3787189722061157e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 5 -2.7591943740844727e-02</internalNodes>
          <leafValues>
            4.1728624701499939e-01 -5.9941995143890381e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 23 -7.2173282504081726e-02</internalNodes>
          <leafValues>
            8.8345170021057129e-01 -3.1439372897148132e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 55 -1.3247877359390259e-02</internalNodes>
          <leafValues>
            4.5952931046485901e-01 -6.1487263441085815e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 44 -2.8672680258750916e-02</internalNodes>
          <leafValues>
            7.5119024515151978e-01 -3.1021735072135925e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>6</maxWeakCount>
      <stageThreshold>-8.6786293983459473e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 10 -5.0555840134620667e-03</internalNodes>
          <leafValues>
            5.3341871500015259e-01 -5.3197669982910156e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 21 -5.5621892213821411e-02</internalNodes>
          <leafValues>
            2.9305782914161682e-01 -9.7561907768249512e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 31 -8.0903246998786926e-04</internalNodes>
          <leafValues>
            6.0472834110260010e-01 -4.7769716382026672e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 52 1.3349696993827820e-02</internalNodes>
          <leafValues>
            -7.6424092054367065e-01 3.1979629397392273e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 58 2.8902366757392883e-03</internalNodes>
          <leafValues>
            2.9684042930603027e-01 -8.1922918558120728e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 41 -4.5548900961875916e-03</internalNodes>
          <leafValues>
            3.4818595647811890e-01 -6.6737806797027588e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>6</maxWeakCount>
      <stageThreshold>-7.3674106597900391e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 32 -4.5859813690185547e-03</internalNodes>
          <leafValues>
            8.7310653924942017e-01 -4.8051187396049500e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 17 -2.7296021580696106e-03</internalNodes>
          <leafValues>
            7.2777169942855835e-01 -3.6045756936073303e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 45 1.5296144410967827e-03</internalNodes>
          <leafValues>
            -9.3852472305297852e-01 4.0158921480178833e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 25 5.9641897678375244e-04</internalNodes>
          <leafValues>
            -5.4676014184951782e-01 5.5651766061782837e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 12 -2.0902529358863831e-03</internalNodes>
          <leafValues>
            6.8965637683868408e-01 -4.6150764822959900e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 57 -6.1767809092998505e-03</internalNodes>
          <leafValues>
            7.1090698242187500e-01 -3.5711455345153809e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>5</maxWeakCount>
      <stageThreshold>-8.1073665618896484e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 9 -4.7603100538253784e-03</internalNodes>
          <leafValues>
            6.9081741571426392e-01 -7.5340104103088379e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 60 1.9844248890876770e-03</internalNodes>
          <leafValues>
            5.8812260627746582e-01 -8.3776009082794189e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 4 -2.6614740490913391e-03</internalNodes>
          <leafValues>
            9.5833986997604370e-01 -5.3540492057800293e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 11 8.8518019765615463e-04</internalNodes>
          <leafValues>
            6.7445152997970581e-01 -7.0046460628509521e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 59 -8.5813738405704498e-04</internalNodes>
          <leafValues>
            -7.1968078613281250e-01 5.9041130542755127e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-4.6661597490310669e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 53 -1.8606133759021759e-02</internalNodes>
          <leafValues>
            1. -6.8654823303222656e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 13 -4.7814548015594482e-03</internalNodes>
          <leafValues>
            1. -6.1001598834991455e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 36 -6.3040107488632202e-03</internalNodes>
          <leafValues>
            -6.1143201589584351e-01 8.2994824647903442e-01</leafValues></_></weakClassifiers></_></stages>
  <features>
    <_>
      <rects>
        <_>
          0 3 15 8 -1.</_>
        <_>
          5 3 5 8 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 5 30 17 -1.</_>
        <_>
          10 5 10 17 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 8 14 14 -1.</_>
        <_>
          7 8 7 14 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 9 12 12 -1.</_>
        <_>
          6 9 6 12 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 10 30 4 -1.</_>
        <_>
          0 12 30 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 12 10 11 -1.</_>
        <_>
          5 12 5 11 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 13 12 8 -1.</_>
        <_>
          6 13 6 8 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 16 12 5 -1.</_>
        <_>
          6 16 6 5 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 18 16 6 -1.</_>
        <_>
          0 18 8 3 2.</_>
        <_>
          8 21 8 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 19 30 5 -1.</_>
        <_>
          10 19 10 5 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 20 16 4 -1.</_>
        <_>
          8 20 8 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          1 20 1 4 -1.</_>
        <_>
          1 22 1 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          1 21 30 2 -1.</_>
        <_>
          11 21 10 2 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          2 0 24 5 -1.</_>
        <_>
          10 0 8 5 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          4 0 24 11 -1.</_>
        <_>
          12 0 8 11 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          4 12 23 12 -1.</_>
        <_>
          4 16 23 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          5 1 13 18 -1.</_>
        <_>
          5 10 13 9 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          5 10 27 4 -1.</_>
        <_>
          5 12 27 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          7 1 18 8 -1.</_>
        <_>
          13 1 6 8 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          7 9 16 15 -1.</_>
        <_>
          7 14 16 5 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          7 12 9 12 -1.</_>
        <_>
          7 16 9 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          8 0 16 14 -1.</_>
        <_>
          8 7 16 7 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          8 15 15 3 -1.</_>
        <_>
          13 15 5 3 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          9 1 15 9 -1.</_>
        <_>
          14 1 5 9 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          9 12 15 12 -1.</_>
        <_>
          9 16 15 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          9 16 15 2 -1.</_>
        <_>
          14 16 5 2 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          9 17 11 6 -1.</_>
        <_>
          9 19 11 2 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          10 0 11 12 -1.</_>
        <_>
          10 6 11 6 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          10 16 12 8 -1.</_>
        <_>
          10 20 12 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          10 17 12 6 -1.</_>
        <_>
          10 19 12 2 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          10 18 12 6 -1.</_>
        <_>
          10 21 12 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          11 6 4 4 -1.</_>
        <_>
          11 8 4 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          11 19 12 3 -1.</_>
        <_>
          11 20 12 1 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          12 1 11 10 -1.</_>
        <_>
          12 6 11 5 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          13 0 7 10 -1.</_>
        <_>
          13 5 7 5 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          13 1 7 6 -1.</_>
        <_>
          13 4 7 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          13 16 10 8 -1.</_>
        <_>
          13 16 5 4 2.</_>
        <_>
          18 20 5 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          14 1 2 6 -1.</_>
        <_>
          14 4 2 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          14 1 5 6 -1.</_>
        <_>
          14 4 5 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          14 13 18 7 -1.</_>
        <_>
          20 13 6 7 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          15 4 2 20 -1.</_>
        <_>
          15 14 2 10 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          16 17 16 6 -1.</_>
        <_>
          16 17 8 3 2.</_>
        <_>
          24 20 8 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          16 20 16 4 -1.</_>
        <_>
          16 20 8 2 2.</_>
        <_>
          24 22 8 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          17 3 15 9 -1.</_>
        <_>
          22 3 5 9 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          17 4 15 5 -1.</_>
        <_>
          22 4 5 5 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          17 8 1 16 -1.</_>
        <_>
          17 16 1 8 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 1 8 16 -1.</_>
        <_>
          18 9 8 8 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 5 14 16 -1.</_>
        <_>
          25 5 7 16 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 9 14 15 -1.</_>
        <_>
          25 9 7 15 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 9 14 6 -1.</_>
        <_>
          18 12 14 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 10 14 12 -1.</_>
        <_>
          25 10 7 12 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 18 14 6 -1.</_>
        <_>
          18 18 7 3 2.</_>
        <_>
          25 21 7 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          19 17 11 6 -1.</_>
        <_>
          19 20 11 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          20 11 5 12 -1.</_>
        <_>
          20 15 5 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          20 16 12 8 -1.</_>
        <_>
          26 16 6 8 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          21 11 4 12 -1.</_>
        <_>
          21 15 4 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          22 13 10 7 -1.</_>
        <_>
          27 13 5 7 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          26 16 6 8 -1.</_>
        <_>
          26 16 3 4 2.</_>
        <_>
          29 20 3 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          29 20 3 4 -1.</_>
        <_>
          29 22 3 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          30 1 1 4 -1.</_>
        <_>
          30 3 1 2 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          30 5 2 13 -1.</_>
        <_>
          31 5 1 13 2.</_></rects>
      <tilted>0</tilted></_></features></cascade>
</opencv_storage>
