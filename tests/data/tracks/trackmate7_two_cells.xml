<?xml version="1.0" encoding="UTF-8"?>
<TrackMate version="7.11.1">
  <Log>TrackMate v7.11.1 started on:
2026-12-20 -- 15:30:00
Starting detection process using 2 threads.
Found 8 spots.
Starting tracking process.
Tracking done.
</Log>
  <Model spatialunits="micron" timeunits="sec">
    <FeatureDeclarations>
      <SpotFeatures>
        <Feature feature="QUALITY" name="Quality" shortname="Quality" dimension="QUALITY" isint="false" />
        <Feature feature="POSITION_X" name="X" shortname="X" dimension="POSITION" isint="false" />
        <Feature feature="POSITION_Y" name="Y" shortname="Y" dimension="POSITION" isint="false" />
        <Feature feature="POSITION_Z" name="Z" shortname="Z" dimension="POSITION" isint="false" />
        <Feature feature="POSITION_T" name="T" shortname="T" dimension="TIME" isint="false" />
        <Feature feature="FRAME" name="Frame" shortname="Frame" dimension="NONE" isint="true" />
        <Feature feature="RADIUS" name="Radius" shortname="R" dimension="LENGTH" isint="false" />
        <Feature feature="VISIBILITY" name="Visibility" shortname="Visibility" dimension="NONE" isint="true" />
        <Feature feature="MEAN_INTENSITY_CH1" name="Mean intensity ch1" shortname="Mean ch1" dimension="INTENSITY" isint="false" />
      </SpotFeatures>
      <EdgeFeatures>
        <Feature feature="SPOT_SOURCE_ID" name="Source spot ID" shortname="Source ID" dimension="NONE" isint="true" />
        <Feature feature="SPOT_TARGET_ID" name="Target spot ID" shortname="Target ID" dimension="NONE" isint="true" />
        <Feature feature="LINK_COST" name="Edge cost" shortname="Cost" dimension="COST" isint="false" />
        <Feature feature="EDGE_TIME" name="Edge time" shortname="Edge T" dimension="TIME" isint="false" />
      </EdgeFeatures>
      <TrackFeatures>
        <Feature feature="TRACK_INDEX" name="Track index" shortname="Index" dimension="NONE" isint="true" />
        <Feature feature="TRACK_ID" name="Track ID" shortname="ID" dimension="NONE" isint="true" />
        <Feature feature="NUMBER_SPOTS" name="Number of spots in track" shortname="N spots" dimension="NONE" isint="true" />
      </TrackFeatures>
    </FeatureDeclarations>
    <AllSpots nspots="8">
      <SpotsInFrame frame="0">
        <Spot ID="1000" name="ID1000" QUALITY="12.5" POSITION_T="0.0" MEAN_INTENSITY_CH1="200.0" FRAME="0" POSITION_X="10.0" POSITION_Y="20.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
        <Spot ID="1100" name="ID1100" QUALITY="13.5" POSITION_T="0.0" MEAN_INTENSITY_CH1="200.0" FRAME="0" POSITION_X="60.0" POSITION_Y="40.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
      </SpotsInFrame>
      <SpotsInFrame frame="1">
        <Spot ID="1001" name="ID1001" QUALITY="12.5" POSITION_T="30.0" MEAN_INTENSITY_CH1="201.0" FRAME="1" POSITION_X="11.5" POSITION_Y="20.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
        <Spot ID="1101" name="ID1101" QUALITY="13.5" POSITION_T="30.0" MEAN_INTENSITY_CH1="201.0" FRAME="1" POSITION_X="59.0" POSITION_Y="41.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
      </SpotsInFrame>
      <SpotsInFrame frame="2">
        <Spot ID="1002" name="ID1002" QUALITY="12.5" POSITION_T="60.0" MEAN_INTENSITY_CH1="202.0" FRAME="2" POSITION_X="13.0" POSITION_Y="21.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
        <Spot ID="1102" name="ID1102" QUALITY="13.5" POSITION_T="60.0" MEAN_INTENSITY_CH1="202.0" FRAME="2" POSITION_X="58.0" POSITION_Y="43.5" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
      </SpotsInFrame>
      <SpotsInFrame frame="3">
        <Spot ID="1003" name="ID1003" QUALITY="12.5" POSITION_T="90.0" MEAN_INTENSITY_CH1="203.0" FRAME="3" POSITION_X="14.0" POSITION_Y="23.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
        <Spot ID="1103" name="ID1103" QUALITY="13.5" POSITION_T="90.0" MEAN_INTENSITY_CH1="203.0" FRAME="3" POSITION_X="58.5" POSITION_Y="45.0" POSITION_Z="0.0" RADIUS="5.0" VISIBILITY="1" />
      </SpotsInFrame>
    </AllSpots>
    <AllTracks>
      <Track name="Track_0" TRACK_INDEX="0" TRACK_ID="0" NUMBER_SPOTS="4">
        <Edge SPOT_SOURCE_ID="1000" SPOT_TARGET_ID="1001" LINK_COST="1.0" EDGE_TIME="15.0" />
        <Edge SPOT_SOURCE_ID="1001" SPOT_TARGET_ID="1002" LINK_COST="2.0" EDGE_TIME="45.0" />
        <Edge SPOT_SOURCE_ID="1002" SPOT_TARGET_ID="1003" LINK_COST="3.0" EDGE_TIME="75.0" />
      </Track>
      <Track name="Track_1" TRACK_INDEX="1" TRACK_ID="1" NUMBER_SPOTS="4">
        <Edge SPOT_SOURCE_ID="1100" SPOT_TARGET_ID="1101" LINK_COST="1.0" EDGE_TIME="15.0" />
        <Edge SPOT_SOURCE_ID="1101" SPOT_TARGET_ID="1102" LINK_COST="2.0" EDGE_TIME="45.0" />
        <Edge SPOT_SOURCE_ID="1102" SPOT_TARGET_ID="1103" LINK_COST="3.0" EDGE_TIME="75.0" />
      </Track>
    </AllTracks>
    <FilteredTracks>
      <TrackID TRACK_ID="0" />
      <TrackID TRACK_ID="1" />
    </FilteredTracks>
  </Model>
  <Settings>
    <ImageData filename="two_cells.tif" folder="/data/" width="128" height="128" nslices="1" nframes="4" pixelwidth="0.65" pixelheight="0.65" voxeldepth="1.0" timeinterval="30.0" />
    <BasicSettings xstart="0" xend="127" ystart="0" yend="127" zstart="0" zend="0" tstart="0" tend="3" />
    <DetectorSettings DETECTOR_NAME="LOG_DETECTOR" TARGET_CHANNEL="1" RADIUS="5.0" THRESHOLD="0.0" DO_MEDIAN_FILTERING="false" DO_SUBPIXEL_LOCALIZATION="true" />
    <InitialSpotFilter feature="QUALITY" value="0.0" isabove="true" />
    <SpotFilterCollection />
    <TrackerSettings TRACKER_NAME="SIMPLE_SPARSE_LAP_TRACKER" CUTOFF_PERCENTILE="0.9" ALTERNATIVE_LINKING_COST_FACTOR="1.05" BLOCKING_VALUE="Infinity">
      <Linking LINKING_MAX_DISTANCE="15.0">
        <FeaturePenalties />
      </Linking>
      <GapClosing ALLOW_GAP_CLOSING="true" GAP_CLOSING_MAX_DISTANCE="15.0" MAX_FRAME_GAP="2">
        <FeaturePenalties />
      </GapClosing>
      <TrackSplitting ALLOW_TRACK_SPLITTING="false" SPLITTING_MAX_DISTANCE="15.0">
        <FeaturePenalties />
      </TrackSplitting>
      <TrackMerging ALLOW_TRACK_MERGING="false" MERGING_MAX_DISTANCE="15.0">
        <FeaturePenalties />
      </TrackMerging>
    </TrackerSettings>
    <TrackFilterCollection />
    <AnalyzerCollection>
      <SpotAnalyzers>
        <Analyzer key="Spot intensity" />
      </SpotAnalyzers>
      <EdgeAnalyzers>
        <Analyzer key="Edge target" />
      </EdgeAnalyzers>
      <TrackAnalyzers>
        <Analyzer key="Track index" />
      </TrackAnalyzers>
    </AnalyzerCollection>
  </Settings>
  <GUIState state="ConfigureViews" />
  <DisplaySettings>{
  "name": "CurrentDisplaySettings",
  "spotUniformColor": "204, 51, 204, 255",
  "trackDisplayMode": "FULL"
}</DisplaySettings>
</TrackMate>
