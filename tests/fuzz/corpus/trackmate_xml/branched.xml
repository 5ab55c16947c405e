<?xml version="1.0" encoding="UTF-8"?>
<TrackMate version="7.11.1">
<Model spatialunits="micron" timeunits="sec">
<AllSpots nspots="6">
<SpotsInFrame frame="0"><Spot ID="1" POSITION_X="0.0" POSITION_Y="0.0" POSITION_Z="0.0" POSITION_T="0.0" FRAME="0"/><Spot ID="5" POSITION_X="10.0" POSITION_Y="0.0" POSITION_Z="0.0" POSITION_T="0.0" FRAME="0"/></SpotsInFrame>
<SpotsInFrame frame="1"><Spot ID="2" POSITION_X="1.0" POSITION_Y="0.5" POSITION_Z="0.0" POSITION_T="30.0" FRAME="1"/><Spot ID="6" POSITION_X="9.0" POSITION_Y="0.0" POSITION_Z="0.0" POSITION_T="30.0" FRAME="1"/></SpotsInFrame>
<SpotsInFrame frame="2"><Spot ID="3" POSITION_X="5.0" POSITION_Y="0.0" POSITION_Z="0.0" POSITION_T="60.0" FRAME="2"/></SpotsInFrame>
<SpotsInFrame frame="3"><Spot ID="4" POSITION_X="6.0" POSITION_Y="1.0" POSITION_Z="0.0" POSITION_T="90.0" FRAME="3"/><Spot ID="7" POSITION_X="4.0" POSITION_Y="-1.0" POSITION_Z="0.0" POSITION_T="90.0" FRAME="3"/></SpotsInFrame>
</AllSpots>
<AllTracks>
<Track name="Track_0" TRACK_ID="0"><Edge SPOT_SOURCE_ID="1" SPOT_TARGET_ID="2"/><Edge SPOT_SOURCE_ID="2" SPOT_TARGET_ID="3"/><Edge SPOT_SOURCE_ID="5" SPOT_TARGET_ID="6"/><Edge SPOT_SOURCE_ID="6" SPOT_TARGET_ID="3"/><Edge SPOT_SOURCE_ID="3" SPOT_TARGET_ID="4"/><Edge SPOT_SOURCE_ID="3" SPOT_TARGET_ID="7"/></Track>
</AllTracks>
<FilteredTracks><TrackID TRACK_ID="0"/></FilteredTracks>
</Model>
<Settings><ImageData filename="cells.tif" timeinterval="30.0"/></Settings>
</TrackMate>
