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
  <stageNum>10</stageNum>
  <stages>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-1.2946707010269165e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 12 -2.5821745395660400e-02</internalNodes>
          <leafValues>
            8.5068494081497192e-01 -9.8571425676345825e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 10 3.1914725899696350e-02</internalNodes>
          <leafValues>
            -9.6525269746780396e-01 8.5624718666076660e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-1.0532991886138916e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 18 3.5193294286727905e-02</internalNodes>
          <leafValues>
            -8.6984813213348389e-01 8.9977562427520752e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 2 -2.7213454246520996e-02</internalNodes>
          <leafValues>
            8.8528978824615479e-01 -8.4154641628265381e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 7 -4.9781560897827148e-02</internalNodes>
          <leafValues>
            6.5809530019760132e-01 -8.8687133789062500e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-1.5535855293273926e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 13 -2.0792320370674133e-02</internalNodes>
          <leafValues>
            7.0557719469070435e-01 -9.2517006397247314e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 21 3.1591728329658508e-02</internalNodes>
          <leafValues>
            -7.5188922882080078e-01 7.6981151103973389e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-3.5113322734832764e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 11 3.0724614858627319e-02</internalNodes>
          <leafValues>
            -8.6626142263412476e-01 8.1896549463272095e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 0 -3.4139752388000488e-02</internalNodes>
          <leafValues>
            5.1512819528579712e-01 -8.7637370824813843e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-2.8230673074722290e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 8 -6.1081320047378540e-02</internalNodes>
          <leafValues>
            6.9307982921600342e-01 -9.2887419462203979e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 19 3.4925527870655060e-03</internalNodes>
          <leafValues>
            -6.6295695304870605e-01 6.4656746387481689e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-4.6994113922119141e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 9 -1.4986798167228699e-02</internalNodes>
          <leafValues>
            5.3395181894302368e-01 -9.7482687234878540e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 5 8.8237673044204712e-03</internalNodes>
          <leafValues>
            -7.7962827682495117e-01 5.0488573312759399e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-1.0514335632324219e+00</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 4 -4.1486322879791260e-02</internalNodes>
          <leafValues>
            6.3596236705780029e-01 -6.7895358800888062e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 20 5.0058420747518539e-03</internalNodes>
          <leafValues>
            -9.2942565679550171e-01 5.1762282848358154e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 15 -5.2339881658554077e-03</internalNodes>
          <leafValues>
            4.0647542476654053e-01 -8.9010280370712280e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>2</maxWeakCount>
      <stageThreshold>-2.9062363505363464e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 17 -3.0799567699432373e-02</internalNodes>
          <leafValues>
            6.9718521833419800e-01 -7.6805102825164795e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 3 -2.1489113569259644e-02</internalNodes>
          <leafValues>
            4.7742739319801331e-01 -9.1105848550796509e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>3</maxWeakCount>
      <stageThreshold>-4.6778118610382080e-01</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 6 -3.2356351613998413e-02</internalNodes>
          <leafValues>
            8.0190843343734741e-01 -8.1751000881195068e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 1 -2.1460503339767456e-03</internalNodes>
          <leafValues>
            9.1306746006011963e-01 -6.5027117729187012e-01</leafValues></_>
        <_>
          <internalNodes>
            0 -1 16 -1.7018467187881470e-03</internalNodes>
          <leafValues>
            1. -5.2720445394515991e-01</leafValues></_></weakClassifiers></_>
    <_>
      <maxWeakCount>1</maxWeakCount>
      <stageThreshold>1.</stageThreshold>
      <weakClassifiers>
        <_>
          <internalNodes>
            0 -1 14 4.9431920051574707e-03</internalNodes>
          <leafValues>
            1. -1.</leafValues></_></weakClassifiers></_></stages>
  <features>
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
          0 8 21 8 -1.</_>
        <_>
          0 12 21 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 10 12 11 -1.</_>
        <_>
          6 10 6 11 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 12 14 11 -1.</_>
        <_>
          7 12 7 11 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          0 13 14 8 -1.</_>
        <_>
          7 13 7 8 2.</_></rects>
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
          6 14 17 9 -1.</_>
        <_>
          6 17 17 3 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          7 12 18 12 -1.</_>
        <_>
          7 16 18 4 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          9 9 16 15 -1.</_>
        <_>
          9 14 16 5 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          10 1 10 8 -1.</_>
        <_>
          10 5 10 4 2.</_></rects>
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
          10 18 12 6 -1.</_>
        <_>
          10 21 12 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          12 0 9 10 -1.</_>
        <_>
          12 5 9 5 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          13 0 6 8 -1.</_>
        <_>
          13 4 6 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          14 1 11 14 -1.</_>
        <_>
          14 8 11 7 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          15 0 3 6 -1.</_>
        <_>
          15 3 3 3 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          16 14 1 9 -1.</_>
        <_>
          16 17 1 3 3.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 1 14 16 -1.</_>
        <_>
          18 9 14 8 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 9 14 11 -1.</_>
        <_>
          25 9 7 11 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          18 20 14 1 -1.</_>
        <_>
          25 20 7 1 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          19 16 2 8 -1.</_>
        <_>
          19 20 2 4 2.</_></rects>
      <tilted>0</tilted></_>
    <_>
      <rects>
        <_>
          20 13 12 7 -1.</_>
        <_>
          26 13 6 7 2.</_></rects>
      <tilted>0</tilted></_></features></cascade>
</opencv_storage>
